#pragma once
// Scenes and measurements shared by the MOL tests.
#include <cmath>
#include <string>
#include <vector>

#include "smawave/core/result.hpp"
#include "smawave/material/params.hpp"
#include "smawave/scene/scene.hpp"

namespace smawave::moltest {

constexpr double kE = 100e9;     // Pa, a non-NiTi elastic rod
constexpr double kRho = 8000.0;  // kg/m^3
inline double kC() { return std::sqrt(kE / kRho); }

// Elastic rod, 1 m, loaded at x = L by a traction step of `S` Pa from t = 0.
inline Scene elastic_scene(int cells, const std::string& integrator, double S = 100e6) {
  Scene s;
  s.name = "mol-elastic";
  s.material.preset = "custom";
  s.material.E_A = kE;
  s.material.E_M = kE;
  s.physics.transformation = false;
  s.physics.plasticity = false;
  s.rod.length = 1.0;
  s.rod.density = kRho;
  s.rod.cells = cells;
  s.loading.kind = LoadKind::traction;
  s.loading.history = History({0.0}, {S}, false);
  s.solver.rod = "mol";
  s.solver.mol_integrator = integrator;
  s.solver.rtol = 1e-6;
  s.output.end_time = 1.5 / kC();
  s.output.plots = false;
  return s;
}

// The stiff transformation scene of cases/stiff_transformation.toml at `cells` cells (Z1 in Pa;
// 10 MPa is Table 2's). Exact waves (rate-independent limit): precursor sqrt(E / rho) =
// 3162.3 m/s carrying 300 MPa, composite shock 300 -> 700 MPa at 1195.2 m/s.
inline Scene stiff_transformation(int cells, double Z1) {
  Scene s;
  s.name = "stiff_transformation";
  s.material = preset("niti-tension");
  s.material.E_A = s.material.E_M = 60e9;
  s.material.sigma_s0_tr = 300e6;
  s.material.sigma_f0_tr = 500e6;
  s.material.eps_m = 0.04;
  s.material.k1 = 0.0;
  s.material.Z1 = Z1;
  s.physics.plasticity = false;
  s.physics.rate_dependence = false;
  s.rod.density = 6000.0;
  s.rod.cells = cells;
  s.loading.history = History({0.0}, {700e6}, false);
  s.solver.rod = "mol";
  s.output.end_time = 0.2e-3;
  s.output.profile_times = {0.2e-3};
  s.output.plots = false;
  return s;
}

// cases/stiff_mol.toml: Table 2 (tension) with Z1, Z2 100 times smaller, 0.2 m, 100 cells, an
// 800 MPa step. Exact composite shock (front tracking): 381 -> 772 MPa at 884.2 m/s.
inline Scene stiff_mol(const std::string& integrator) {
  Scene s;
  s.name = "stiff_mol";
  s.material = preset("niti-tension");
  s.material.nominal_strain_rate = 1000.0;
  s.material.Z1 = 0.1e6;
  s.material.Z2 = 1.7e6;
  s.physics.rate_dependence = false;
  s.rod.length = 0.2;
  s.rod.density = 6450.0;
  s.rod.cells = 100;
  s.loading.history = History({0.0}, {800e6}, false);
  s.solver.rod = "mol";
  s.solver.mol_integrator = integrator;
  s.solver.rtol = 1e-5;
  s.output.end_time = 0.05e-3;
  s.output.profile_times = {0.025e-3, 0.05e-3};
  s.output.plots = false;
  return s;
}

// x where the profile first reaches `level` coming from the fixed end (linear interpolation).
inline double crossing(const Profile& p, double level) {
  for (std::size_t i = 1; i < p.x.size(); ++i)
    if (p.stress[i - 1] < level && p.stress[i] >= level) {
      const double w = (level - p.stress[i - 1]) / (p.stress[i] - p.stress[i - 1]);
      return p.x[i - 1] + w * (p.x[i] - p.x[i - 1]);
    }
  return std::nan("");
}

inline double max_of(const std::vector<double>& v) {
  double m = -INFINITY;
  for (double x : v) m = std::max(m, x);
  return m;
}
inline double min_of(const std::vector<double>& v) {
  double m = INFINITY;
  for (double x : v) m = std::min(m, x);
  return m;
}

}  // namespace smawave::moltest
