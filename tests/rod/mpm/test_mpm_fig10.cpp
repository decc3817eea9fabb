// MPM rod on the paper's Fig. 10 scene (cases/fig10_three_wave.toml: tension preset, 500 MPa for
// 0.075 ms then 1000 MPa, to 0.3 ms): the three-wave structure, the transformation front behind
// the austenite elastic front, the faster second (composite) wave catching it up, and the time
// at which it overtakes the transformation front, compared with the exact reference.
#define BOOST_TEST_MODULE mpm_fig10
#include <boost/test/unit_test.hpp>

#include "../front_line.hpp"

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "smawave/io/case.hpp"
#include "smawave/rod/mpm.hpp"

using namespace smawave;

namespace {

// Leftmost x (m) where the stress rises through `level` (Pa), scanning from the fixed end;
// linear interpolation between the x-t samples.
std::optional<double> front_at(const XTField& xt, std::size_t it, double level) {
  for (std::size_t ix = 0; ix < xt.x.size(); ++ix) {
    if (xt.at(it, ix) > level) {
      if (ix == 0) return xt.x[0];
      const double a = xt.at(it, ix - 1), b = xt.at(it, ix);
      return xt.x[ix - 1] + (level - a) / (b - a) * (xt.x[ix] - xt.x[ix - 1]);
    }
  }
  return std::nullopt;
}

using smawave::test::Line;

// Least-squares line x(t) = x0 - speed t over the samples with t in [t0, t1].
Line fit_front(const XTField& xt, double level, double t0, double t1) {
  std::vector<double> ts, xs;
  for (std::size_t it = 0; it < xt.t.size(); ++it) {
    const double t = xt.t[it];
    if (t < t0 || t > t1) continue;
    const auto x = front_at(xt, it, level);
    if (!x) continue;
    ts.push_back(t);
    xs.push_back(*x);
  }
  return smawave::test::fit_front_line(ts, xs);
}

Scene fig10(int cells) {
  return io::load_case(std::string(SMAWAVE_SOURCE_DIR) + "/cases/fig10_three_wave.toml",
                       {"rod.cells=" + std::to_string(cells), "output.plots=false"})
      .scene;
}

}  // namespace

BOOST_AUTO_TEST_CASE(three_waves_and_the_overtaking_time) {
  const Scene s = fig10(500);
  const RodResult r = run_mpm(s);
  const double T = s.output.end_time;  // 0.3 ms

  // Plateau levels (Pa): precursor at the transformation start sigma_s0 = 380 MPa, the first
  // load 500 MPa, the second wave up to ~860 MPa (reference). Fronts are tracked at the
  // midpoints between consecutive plateaus.
  const double pre = s.material.sigma_s0_tr;
  const Line elastic = fit_front(r.xt, 0.5 * pre, 0.02e-3, T);
  const Line transformation = fit_front(r.xt, 0.5 * (pre + 500e6), 0.1e-3, T);
  const Line second = fit_front(r.xt, 0.5 * (500e6 + 860e6), 0.1e-3, T);
  BOOST_REQUIRE(elastic.n > 10 && transformation.n > 10 && second.n > 10);

  // Where the two lines meet: the second wave overtakes the transformation front.
  const double t_over = (second.x0 - transformation.x0) / (second.speed - transformation.speed);
  BOOST_TEST_MESSAGE("MPM 500 cells: austenite elastic " << elastic.speed << " m/s, transformation "
                     << transformation.speed << " m/s, second wave " << second.speed
                     << " m/s; overtaking at " << t_over * 1e3 << " ms");

  // The exact reference of the same scene (run_reference, commit 012bf64, driven backbone):
  // transformation 892.5 m/s, composite 1021.9 m/s, overtaking at 0.075 ms c2 / (c2 - c1)
  // = 0.59 ms. Kept as numbers: this test checks the MPM rod, not the reference.
  const double c_tr = 892.5, c_comp = 1021.9;
  const double t_over_ref = 0.075e-3 * c_comp / (c_comp - c_tr);

  // The austenite elastic front moves at sqrt(E_A / rho) (2879 m/s with rho = 6450).
  const double C_A = std::sqrt(s.material.E_A / s.rod.density);
  BOOST_TEST(std::abs(elastic.speed - C_A) / C_A < 0.01);
  // The transformation front runs behind the elastic one; the second wave is faster than it
  // and catches it up; the second wave's speed is the reference's within 5%.
  BOOST_TEST(transformation.speed < 0.5 * elastic.speed);
  BOOST_TEST(second.speed > transformation.speed);
  BOOST_TEST(std::abs(second.speed - c_comp) / c_comp < 0.05);
  // The overtaking time. Refining (cells x 2 particles): 250 -> 0.350 ms, 500 -> 0.310,
  // 1000 -> 0.294, 2000 -> 0.287 ms: MPM converges to about 0.29 ms, the paper's "disappears
  // at 0.3 ms". Band at 500 cells: [0.26, 0.36] ms (the converged value and the 250-cell one).
  BOOST_TEST(t_over > 0.26e-3);
  BOOST_TEST(t_over < 0.36e-3);
  // The reference's transformation front is faster (892 against ~770 m/s converged), so its
  // overtaking comes about twice as late (0.59 ms): see docs/mpm.md for why.
  BOOST_TEST(transformation.speed < c_tr);
  BOOST_TEST(t_over < t_over_ref);
}

// Every point integrator drives the MPM rod (Fig. 10 scene, 200 cells, to 0.15 ms): the energy
// balance closes, every particle update is one advance() call, elastic points never enter an
// ODE solver, and the four accurate integrators agree on the external work.
BOOST_AUTO_TEST_CASE(every_point_integrator) {
  Scene s = fig10(200);
  s.output.end_time = 0.15e-3;
  s.output.profile_times = {0.15e-3};
  s.solver.point_integrator = PointMethod::return_map;
  const RodResult base = run_mpm(s);
  const double W0 = base.energy.back().external_work;
  for (const auto& entry : point_integrators()) {
    const std::string name(entry.name);
    s.solver.point_integrator = entry.id;
    const RodResult r = run_mpm(s);
    const auto& e = r.energy.back();
    BOOST_TEST_MESSAGE(name << ": W " << e.external_work << " J, balance error " << e.balance_error
                            << ", point calls " << r.stats.at("point_calls") << ", elastic skips "
                            << r.stats.at("point_elastic_skips") << ", rhs evals "
                            << r.stats.at("point_rhs_evals") << ", cpu " << r.stats.at("cpu_s"));
    BOOST_TEST(r.method == std::string("musl/gimp/") + name);
    // One call per update made (the particles still at rest are skipped, solver.mpm_skip_rest).
    BOOST_TEST(r.stats.at("point_calls") == r.stats.at("particle_updates_active"));
    BOOST_TEST(r.stats.at("point_elastic_skips") > 0.2 * r.stats.at("point_calls"));
    BOOST_TEST(std::abs(e.balance_error) < 0.02);
    // semi-implicit (eq. 46, one fixed-point pass per step) transforms less here: W is 12%
    // higher at 200 cells; the four others agree within 1%.
    if (name != "semi-implicit")
      BOOST_TEST(std::abs(e.external_work - W0) / W0 < 0.01);
  }
}

// A velocity-loaded end (impact) runs and the end moves with the prescribed velocity.
BOOST_AUTO_TEST_CASE(velocity_loading) {
  Scene s = fig10(200);
  s.loading.kind = LoadKind::velocity;
  s.loading.history = History({0.0, 0.05e-3}, {0.0, 20.0}, true);  // ramp to 20 m/s
  s.output.end_time = 0.1e-3;
  s.output.profile_times = {0.1e-3};
  s.output.gauges = {1.0};
  const RodResult r = run_mpm(s);
  const auto& g = r.gauges[0];
  BOOST_TEST(std::abs(g.velocity.back() - 20.0) < 1.0);
  // Before the end has moved a cell the end displacement is the integral of the ramp:
  // 20 m/s * (0.05 ms / 2 + 0.05 ms) = 1.5 mm.
  BOOST_TEST(std::abs(r.stats.at("end_position_m") - 1.0 - 1.5e-3) < 0.2e-3);
  BOOST_TEST(r.energy.back().external_work > 0.0);
  BOOST_TEST(std::abs(r.energy.back().balance_error) < 0.05);
}
