#pragma once
// Scenes and measurements shared by the MOL tests.
#include <cmath>
#include <string>
#include <vector>

#include "smawave/core/result.hpp"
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
