#pragma once
// What a rod solver (MPM, MOL, reference) returns: fields and statistics only. The analysis
// layer measures the wave table from it (analysis::measure -> Measurements; the reference's
// exact waves are its own members below, never measured ones); the io layer writes both.
#include <map>
#include <string>
#include <vector>

#include "smawave/core/waves.hpp"

namespace smawave {

struct Profile {
  double t = 0.0;                 // s (requested output time)
  std::vector<double> x;          // m (reference coordinates, from the fixed end)
  std::vector<double> stress;     // Pa
  std::vector<double> velocity;   // m/s
  std::vector<double> strain;     // -
};

struct GaugeSeries {
  double x = 0.0;                 // m
  std::vector<double> t;          // s
  std::vector<double> stress;     // Pa
  std::vector<double> velocity;   // m/s
};

// Stress on a fixed x grid at regular times: the input of the front analysis and x-t plots.
struct XTField {
  std::vector<double> x;          // m
  std::vector<double> t;          // s
  std::vector<double> stress;     // Pa, row-major: stress[it * x.size() + ix]
  double at(std::size_t it, std::size_t ix) const { return stress[it * x.size() + ix]; }
};

struct EnergyRecord {
  double t = 0.0;                 // s
  double external_work = 0.0;     // J (per unit area times area)
  double kinetic = 0.0;
  double stored = 0.0;
  double dissipated = 0.0;
  double hypoelastic = 0.0;       // J, lost by the hypoelastic law when E changes with n
                                  // (Model1D::hypoelastic_power; 0 where E is constant)
  double balance_error = 0.0;     // (W - K - U - D - hypoelastic) / max(W, tiny)
};

struct RodResult {
  std::string solver;                     // "mpm" | "mol" | "reference"
  std::string method;                     // e.g. "musl/linear/return-map", "imex/muscl"
  std::vector<Profile> profiles;
  std::vector<GaugeSeries> gauges;
  XTField xt;
  std::vector<EnergyRecord> energy;
  // The reference's exact wave table and reflection (front tracking of the backbone); empty and
  // absent for MPM and MOL, whose measured waves live in analysis::Measurements only.
  std::vector<Wave> exact_waves;
  Reflection exact_reflection;
  std::map<std::string, double> stats;    // integrator statistics, steps, dt, cpu_s, ...
  // The SUNDIALS integrator's own statistics (ARKStepPrintAllStats / CVodePrintAllStats), as a
  // table and as CSV; empty for solvers without one SUNDIALS integrator (MPM, reference).
  std::string sundials_stats_table, sundials_stats_csv;
  std::vector<std::string> notes;         // validity remarks (e.g. reference unloading)
};

}  // namespace smawave
