#pragma once
// Scenes and measurements shared by the MPM rod tests.
#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "smawave/core/result.hpp"
#include "smawave/io/case.hpp"
#include "smawave/scene/scene.hpp"

namespace smawave::test {

// cases/<case_name>.toml on the MPM rod, without figures, with the --set edits `sets`.
// The ringing remedies of the MPM defaults switched off (the hourglass control and the martensite
// viscosity c_X; the defaults before them): what the tests of each remedy compare with.
// The odd-even mode's remedies off: the hourglass control, c_X and the cell mixing.
inline const std::vector<std::string> kNoRemedies = {"solver.mpm_hourglass=0", "solver.mpm_viscosity_martensite=0",
                                                     "solver.mpm_cell_mix=0"};

// A scene's loaded end as a velocity end: 5 m/s from t = 0 (the variant lists' edit).
inline void velocity_end(Scene& s) {
  s.loading.kind = LoadKind::velocity;
  s.loading.history = History({0.0}, {5.0}, false);  // m/s
}

inline Scene mpm_case(const std::string& case_name, std::vector<std::string> sets) {
  sets.push_back("output.plots=false");
  sets.push_back("solver.rod=\"mpm\"");
  return io::load_case(std::string(SMAWAVE_SOURCE_DIR) + "/cases/" + case_name + ".toml", sets).scene;
}

// An elastic rod that is not NiTi: E = 100 GPa, rho = 8000 kg/m^3 (C = 3535.5 m/s), 1 m long,
// both flows off, a step traction `load` (Pa) at x = L from t = 0.
inline Scene elastic_rod(int cells, double end_time, double load = 100e6) {
  Scene s;
  s.name = "elastic-steel-like";
  s.material.preset = "custom";
  s.material.E_A = 100e9;
  s.material.E_M = 100e9;
  s.physics.transformation = false;
  s.physics.plasticity = false;
  s.physics.rate_dependence = false;
  s.rod.length = 1.0;
  s.rod.density = 8000.0;
  s.rod.cells = cells;
  s.rod.particles_per_cell = 2;
  s.rod.cfl = 0.5;
  s.loading.kind = LoadKind::traction;
  s.loading.history = History({0.0}, {load}, false);
  s.output.end_time = end_time;
  s.output.plots = false;
  return s;
}

inline double elastic_speed() { return std::sqrt(100e9 / 8000.0); }

// First time the gauge's stress crosses `level` (linear interpolation between samples).
inline std::optional<double> arrival(const GaugeSeries& g, double level) {
  for (std::size_t k = 1; k < g.t.size(); ++k) {
    const double a = g.stress[k - 1] - level, b = g.stress[k] - level;
    if ((a < 0.0) != (b < 0.0) || b == 0.0) {
      const double w = a / (a - b);
      return g.t[k - 1] + w * (g.t[k] - g.t[k - 1]);
    }
  }
  return std::nullopt;
}

// Mean of a gauge's stress over [t0, t1].
inline double mean_stress(const GaugeSeries& g, double t0, double t1) {
  double s = 0.0;
  int n = 0;
  for (std::size_t k = 0; k < g.t.size(); ++k)
    if (g.t[k] >= t0 && g.t[k] <= t1) {
      s += g.stress[k];
      ++n;
    }
  return n ? s / n : std::nan("");
}

// Speed of the composite shock (or of a martensite elastic front in its place) in a wave list;
// NaN when there is none.
inline double composite_speed_of(const std::vector<Wave>& waves) {
  for (const auto& w : waves)
    if (w.kind == "composite" || w.kind == "martensite_elastic") return w.speed;
  return std::nan("");
}

// The ringing behind the composite shock of cases/verify_rate_independent.toml at 0.2 ms, as
// scripts/mpm/ringing.py DIR 0.2 380 700 0.6 0.98 measures it (docs/mpm.md, "Ringing behind a
// shock"): on the profile at 0.2 ms, between x = 0.6 and 0.98 m, from the first particle that
// reaches 700 MPa after passing the mid level (540 MPa; the shock, 380 -> 700 MPa, runs toward
// x = 0), the largest |sigma - median| over the jump (320 MPa). NaN without that profile or with
// at most 10 particles in the zone.
// The ringing behind a shock from `ahead` to `behind` (Pa, either sign) in the profile at t (s):
// over the particles in [x_lo, x_hi] m, from the first that is past the mid level and reaches
// the behind level, the largest deviation from the median of the zone, over the jump
// (scripts/mpm/ringing.py's particle measure, docs/mpm.md). NaN when the profile or the zone is
// missing.
inline double shock_ringing(const RodResult& r, double t, double ahead, double behind, double x_lo, double x_hi) {
  const auto pr = std::find_if(r.profiles.begin(), r.profiles.end(),
                               [t](const Profile& p) { return std::abs(p.t - t) < 1e-12; });
  if (pr == r.profiles.end()) return std::nan("");
  const double sg = behind < ahead ? -1.0 : 1.0, mid = 0.5 * (ahead + behind);
  std::vector<double> zone;
  bool past_mid = false, reached = false;
  for (std::size_t k = 0; k < pr->x.size(); ++k) {
    const double x = pr->x[k], s = pr->stress[k];
    if (x < x_lo || x > x_hi) continue;
    past_mid = past_mid || sg * (s - mid) > 0.0;
    reached = reached || (past_mid && sg * (s - behind) >= 0.0);
    if (reached) zone.push_back(s);
  }
  if (zone.size() <= 10) return std::nan("");
  std::vector<double> sorted = zone;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2), sorted.end());
  const double plateau = sorted[sorted.size() / 2];
  double dev = 0.0;
  for (double s : zone) dev = std::max(dev, std::abs(s - plateau));
  return dev / std::abs(behind - ahead);
}

// Behind the composite shock of verify_rate_independent (380 -> 700 MPa) at 0.2 ms.
inline double composite_ringing(const RodResult& r) { return shock_ringing(r, 2e-4, 380e6, 700e6, 0.6, 0.98); }

}  // namespace smawave::test
