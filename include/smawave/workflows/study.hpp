#pragma once
// Work-precision and stability studies (issue [study]): `smawave study work-precision|stability`.
//
// Work-precision, point level: each point integrator drives a strain path (Fig. 8: tension at
// 1000 1/s to 0.12, rate dependence off; Fig. 16: compression at 3000 1/s) with advance() calls of
// a macro step dt, as the rod does. The adaptive integrators (arkode-dirk, arkode-erk, cvode-bdf)
// vary rtol (atol scaled with it) at dt = macro_step; the fixed-step ones (semi-implicit,
// return-map) vary dt. Error: max_t |sigma - sigma_ref| / max_t |sigma_ref| over the macro-step
// ends, against cvode-bdf at rtol 1e-12 (a tightly converged solution: the exact path does not
// depend on the macro step because the strain rate is constant). Cost: thread CPU time
// (CLOCK_THREAD_CPUTIME_ID) per advance() call, best of `repeats`, and RHS evaluations.
//
// Work-precision, rod level: MOL with each of its integrators across tolerances (at base_cells)
// and across cell counts (at base_rtol), MPM with each point integrator across cell counts.
// Error = max(arrival, profile): arrival = max over gauges of |t_half - t_half_ref| / t_half_ref,
// where t_half is the first time a gauge reaches half of its first plateau (found on the
// reference's gauge); profile = int |sigma - sigma_ref| dx / (L max |sigma_ref|) at end_time.
// The reference is run_reference for an elastic scene (exact) and otherwise a converged MOL run
// (imex, reference_cells, rtol 1e-8). Cost: thread CPU time of the whole run.
//
// Stability: one parameter at a time away from the case: the time step (point integrators: the
// adaptive ARKODE methods take one fixed internal step per call of that size, cvode-bdf and the
// fixed-step methods a macro step of that size; MPM: the CFL factor with solver.force_dt),
// the overstress scales Z1, Z2 (times z_scale), the exponents n1 = n2, and the tolerance
// (point rtol or iteration tolerance; MOL rtol). Each run is ok, inaccurate (error above `band`
// against a converged run of the same problem) or failed (the solver's own code and message from
// SolverError, an InputError from the generated setting, or the first non-finite value).
// Nothing thrown by a run escapes the study: failures are results.
//
// The errors are analysis/metrics.hpp's (path_error, rod_error): the study runs, the analysis
// layer measures. Runs execute on the project's task pool (`jobs`, 0 = all cores); progress is printed as
// "[k/N] ..." lines, or a bar when stdout is a terminal. Outputs go into the OutputStage:
// work_precision.csv or stability.csv and PNG charts from scripts/plot_study.py.
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "smawave/io/case.hpp"
#include "smawave/io/output.hpp"

namespace smawave::workflows {

struct StudyOptions {
  int jobs = 0;               // runs in parallel; 0 = all cores
  bool full = false;          // the long study (more settings, finer resolutions)
  bool progress = true;       // print progress to stdout
  bool plots = true;          // run scripts/plot_study.py
  std::string level = "all";  // "point" | "rod" | "all"
  double band = 0.05;         // stability: error above this is "inaccurate"

  // Unset optionals and zero values take the defaults (short or --full) listed in study.cpp;
  // an empty sweep is skipped.
  std::vector<std::string> point_cases;   // point problems (default Fig. 8 and Fig. 16 at 3000 1/s)
  std::vector<std::string> point_methods; // default: point_integrator_names()
  std::vector<std::string> mol_methods;   // default: mol_integrator_names()
  double point_strain_max = 0.0;          // |peak strain| of the point paths; 0 = the case's
  std::optional<std::vector<double>> tolerances;         // point rtol of the adaptive integrators
  std::optional<std::vector<double>> macro_steps;        // s, dt of the fixed-step integrators
  double macro_step = 1e-7;               // s, dt of the adaptive point runs (0.1 us)
  int repeats = 0;                        // timing repeats (best of); 0 = 3 (5 with full)
  std::optional<std::vector<double>> rod_tolerances;     // MOL rtol sweep (at base_cells)
  std::optional<std::vector<int>> rod_cells;             // cell sweep of MOL and MPM (at base_rtol)
  int base_cells = 0;                     // 0 = 100 (200 with full)
  double base_rtol = 0.0;                 // 0 = 1e-5 (1e-6 with full)
  int reference_cells = 0;                // converged MOL run; 0 = 2 x the finest of rod_cells

  // Stability sweeps.
  std::optional<std::vector<double>> stab_steps;         // s, point time steps
  std::optional<std::vector<double>> stab_cfl;           // MPM CFL factors
  std::optional<std::vector<double>> stab_z_scales;      // Z1, Z2 multipliers
  std::optional<std::vector<double>> stab_n;             // n1 = n2 values
  std::optional<std::vector<double>> stab_tolerances;    // point rtol / iteration tolerance, MOL rtol
  int stab_cells = 0;                     // rod runs; 0 = min(case cells, 100 (200 with full))
  long mol_step_budget = 200000;          // solver.mol_max_steps of the stability MOL runs
  long point_step_budget = 2000000;       // internal point steps along one path (study budget)
};

struct WorkPrecisionRow {
  std::string level;    // "point" | "rod"
  std::string problem;  // point: case stem (fig08_backbone, ...); rod: the case's name
  std::string solver;   // "point" | "mpm" | "mol"
  std::string method;   // integrator name (point integrators, MOL integrators)
  std::string sweep;    // "tolerance" | "step" | "resolution"
  std::string setting;  // label: "rtol=1e-06", "dt=0.1us", "cells=100"
  double tolerance = 0.0, dt = 0.0;  // rtol; s (point macro step, or rod step if known)
  int cells = 0;
  bool failed = false;
  std::string message;  // failure (solver's own diagnosis) or remark
  // Relative errors (NaN: not measured; the CSV cell is then blank).
  double error = std::numeric_limits<double>::quiet_NaN();
  double error_arrival = std::numeric_limits<double>::quiet_NaN();   // rod only
  double error_profile = std::numeric_limits<double>::quiet_NaN();   // rod only
  double cpu_s = 0.0;            // point: best total CPU of the path; rod: the whole run
  double cpu_per_update = 0.0;   // s per advance() call (point) / per cell or particle step (rod)
  double updates = 0.0;          // advance() calls, or cell/particle updates
  double rhs_evals = 0.0, steps = 0.0, failures = 0.0;
  std::string reference;         // what the error is measured against
};

struct StabilityRow {
  std::string level;      // "point" | "rod"
  std::string solver;     // "point" | "mpm" | "mol"
  std::string method;
  std::string parameter;  // "dt_us" | "cfl" | "z_scale" | "n" | "rtol" | "iter_tol"
  double value = 0.0;
  std::string outcome;    // "ok" | "inaccurate" | "failed"
  std::string message;
  double error = -1.0;    // < 0: not measured
  double cpu_s = 0.0, rhs_evals = 0.0, steps = 0.0;
};

// Run the work-precision study. `lc` is the command's case: the rod level runs on it when it
// has a [loading] history (otherwise the rod level is skipped with a note). Writes
// work_precision.csv (+ charts) into the stage and returns the rows.
std::vector<WorkPrecisionRow> study_work_precision(const io::LoadedCase& lc, const StudyOptions& opt,
                                                   const io::OutputStage& stage,
                                                   std::vector<std::string>& notes);

// Run the stability study on `lc`: point integrators on the case's material and [point] path,
// MPM and MOL on its rod scene (when it has a [loading] history). Writes stability.csv and one
// map per method (stability_<solver>_<method>.png).
std::vector<StabilityRow> study_stability(const io::LoadedCase& lc, const StudyOptions& opt,
                                          const io::OutputStage& stage, std::vector<std::string>& notes);

// CSV writers (also used by the tests); numbers never print as NaN (a blank cell instead).
void write_work_precision_csv(const std::filesystem::path& file, const std::vector<WorkPrecisionRow>& rows);
void write_stability_csv(const std::filesystem::path& file, const std::vector<StabilityRow>& rows);

}  // namespace smawave::workflows
