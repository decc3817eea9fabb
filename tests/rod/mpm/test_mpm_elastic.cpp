// MPM rod, elastic verification on a rod that is not NiTi (E = 100 GPa, rho = 8000 kg/m^3,
// C = sqrt(E / rho) = 3535.5 m/s): front speed, reflection at the fixed end, energy balance,
// convergence of the arrival time, every update order and shape function, and input checks.
#define BOOST_TEST_MODULE mpm_elastic
#include <boost/test/data/monomorphic.hpp>
#include <boost/test/data/test_case.hpp>
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <vector>

#include "mpm_test_util.hpp"
#include "smawave/core/error.hpp"
#include "smawave/rod/mpm.hpp"

using namespace smawave;
namespace bdata = boost::unit_test::data;

namespace {

// Speed of the front from its arrival at half the step amplitude at two gauges, 0.5 m apart,
// both far from the ends.
double measured_speed(Scene s) {
  const double C = test::elastic_speed(), L = s.rod.length;
  s.output.end_time = 0.9 * L / C;
  s.output.gauges = {0.25, 0.75};
  const RodResult r = run_mpm(s);
  const double level = 0.5 * s.loading.history.values().front();
  const auto t_near = test::arrival(r.gauges[1], level);  // x = 0.75, reached first
  const auto t_far = test::arrival(r.gauges[0], level);
  BOOST_REQUIRE(t_near && t_far);
  return 0.5 / (*t_far - *t_near);
}

}  // namespace

BOOST_AUTO_TEST_CASE(front_speed_is_the_bar_speed) {
  const double C = test::elastic_speed();
  const double c = measured_speed(test::elastic_rod(1000, 0.0));
  BOOST_TEST_MESSAGE("front speed " << c << " m/s, sqrt(E/rho) " << C << " m/s, rel. error "
                                    << (c - C) / C);
  BOOST_TEST(std::abs(c - C) / C < 0.005);
}

// Every update order with every shape function carries the front at the bar speed (USL with
// linear shapes is the exception: see usl_linear_small_mass_instability).
BOOST_DATA_TEST_CASE(front_speed_every_variant,
                     bdata::make(names_of(mpm_updates())) * bdata::make(names_of(mpm_shapes())),
                     update, shape) {
  if (update == "usl" && shape == "linear") return;
  Scene s = test::elastic_rod(600, 0.0);
  s.solver.mpm_update = parse_name<MpmUpdate>(update);
  s.solver.mpm_shape = parse_name<MpmShape>(shape);
  // The scheme's own viscosity defaults (USL's, scene.hpp), as the loader gives them.
  s.solver.mpm_viscosity_linear = default_viscosity_linear(s.solver, s.physics);
  s.solver.mpm_viscosity_quadratic = default_viscosity_quadratic(s.solver, s.physics);
  const double C = test::elastic_speed();
  const double c = measured_speed(s);
  BOOST_TEST_MESSAGE(update << "/" << shape << ": front speed " << c << " m/s, rel. error "
                            << (c - C) / C);
  BOOST_TEST(std::abs(c - C) / C < 0.005);
}

// USL with linear hats is unstable in tension as soon as the last particle crosses a node: the
// node just reached has a mass m_p w (w -> 0) but the force -V sigma / h, and USL takes the
// strain rate from its velocity (the small-mass problem that MUSL was made for). The run must
// stop with a SolverError, never return garbage. Here the last particle (h / 4 from the end)
// crosses the node at x = L after about 1.2e-4 s.
BOOST_AUTO_TEST_CASE(usl_linear_small_mass_instability) {
  Scene s = test::elastic_rod(600, 2.0e-4);
  s.solver.mpm_update = MpmUpdate::usl;
  s.solver.mpm_shape = MpmShape::linear;
  BOOST_CHECK_THROW(run_mpm(s), SolverError);
  s.output.end_time = 1.0e-4;  // before the crossing: fine
  BOOST_CHECK_NO_THROW(run_mpm(s));
}

BOOST_AUTO_TEST_CASE(fixed_end_reflection_doubles_the_stress) {
  const double C = test::elastic_speed(), L = 1.0, load = 100e6;
  Scene s = test::elastic_rod(400, 1.5 * L / C, load);
  s.solver.mpm_shape = MpmShape::gimp;
  s.output.gauges = {0.0, 0.5};
  const RodResult r = run_mpm(s);
  // Incident plateau at mid-rod, then the stress at the wall after the reflection.
  const double incident = test::mean_stress(r.gauges[1], 0.7 * L / C, 1.4 * L / C);
  const double wall = test::mean_stress(r.gauges[0], 1.1 * L / C, 1.5 * L / C);
  BOOST_TEST_MESSAGE("incident " << incident << " Pa, at the wall " << wall << " Pa, ratio "
                                 << wall / load);
  BOOST_TEST(std::abs(incident - load) / load < 0.01);
  BOOST_TEST(std::abs(wall - 2.0 * load) / (2.0 * load) < 0.01);
}

// Before the reflection from the wall returns to the loaded end (t < 2 L / C) the end moves
// at sigma / (rho C): W(t) = sigma^2 A t / (rho C). Behind the incident wave K = U; behind the
// reflected one v = 0 and the stress is 2 sigma: at 1.5 L / C, K = W / 6.
BOOST_AUTO_TEST_CASE(energy_balance_elastic) {
  const double C = test::elastic_speed(), L = 1.0, sigma = 100e6, rho = 8000.0;
  for (const char* shape : {"linear", "gimp", "bspline2"}) {
    Scene s = test::elastic_rod(400, 1.8 * L / C, sigma);
    s.solver.mpm_shape = parse_name<MpmShape>(shape);
    // Linear hats without the extrema-switched viscosity: with the default c_E = 0.5 their
    // cell-crossing noise puts the external work 3.1% off at 1.5 L / C (measured), the balance
    // still within the 1% checked below.
    if (std::string(shape) == "linear") s.solver.mpm_viscosity_extrema = 0.0;
    s.output.profile_times = {0.5 * L / C, 1.0 * L / C, 1.5 * L / C};
    const RodResult r = run_mpm(s);
    BOOST_REQUIRE_EQUAL(r.energy.size(), 4u);
    const double kinetic_share[] = {0.5, 0.5, 1.0 / 6.0};
    for (std::size_t k = 0; k < r.energy.size(); ++k) {
      const auto& e = r.energy[k];
      BOOST_TEST_MESSAGE(shape << " t = " << e.t << " W " << e.external_work << " K " << e.kinetic
                               << " U " << e.stored << " error " << e.balance_error);
      BOOST_TEST(std::abs(e.balance_error) < 0.01);
      // Linear hats: the particles that cross a node perturb the end (cell-crossing noise).
      const double W_exact = sigma * sigma * e.t / (rho * C);
      const double tol = std::string(shape) == "linear" ? 0.03 : 0.015;
      BOOST_TEST(std::abs(e.external_work - W_exact) / W_exact < tol);
      if (k < 3) BOOST_TEST(std::abs(e.kinetic / e.external_work - kinetic_share[k]) < 0.02);
    }
  }
}

// Refinement: the arrival time at half the step amplitude converges to the exact L/2C.
BOOST_AUTO_TEST_CASE(arrival_time_converges) {
  const double C = test::elastic_speed(), L = 1.0;
  const double exact = 0.5 * L / C;
  std::vector<double> err;
  for (int cells : {100, 200, 400, 800}) {
    Scene s = test::elastic_rod(cells, 0.75 * L / C);
    s.output.gauges = {0.5};
    const RodResult r = run_mpm(s);
    const auto t = test::arrival(r.gauges[0], 50e6);
    BOOST_REQUIRE(t);
    err.push_back(std::abs(*t - exact));
    BOOST_TEST_MESSAGE("cells " << cells << " arrival " << *t << " s, exact " << exact
                                << " s, error " << err.back());
  }
  for (std::size_t k = 1; k < err.size(); ++k) {
    const double order = std::log2(err[k - 1] / err[k]);
    BOOST_TEST_MESSAGE("observed order " << order);
    BOOST_TEST(err[k] < err[k - 1]);
  }
}

// Bad option values (update order, shape, traction, cells) are refused at load: see
// tests/io/test_case.cpp, rod_solver_options_are_checked_at_load.

// A step above the stable limit h / C is refused unless the scene forces it.
BOOST_AUTO_TEST_CASE(step_above_stable_limit) {
  Scene s = test::elastic_rod(50, 1e-4);
  const double h = 1.0 / 50, C = test::elastic_speed();
  s.solver.dt = 1.2 * h / C;
  BOOST_CHECK_THROW(run_mpm(s), InputError);
  // rod.cfl = 1.5 without force_dt is refused at load (tests/io/test_case.cpp).
  // Forced (USL, linear): the run goes unstable and stops with a SolverError.
  s.solver.force_dt = true;
  s.rod.cfl = 0.5;
  s.solver.mpm_update = MpmUpdate::usl;
  s.solver.dt = 1.2 * h / C;
  s.output.end_time = 1e-3;
  s.output.xt_interval = 1e-3;
  BOOST_CHECK_THROW(run_mpm(s), SolverError);
  // A stable explicit step is accepted and used: 0.9 of h / (C (sqrt(1 + a^2) + a)), a = c_L + c_E
  // (the default viscosities, docs/mpm.md "Time step").
  Scene ok = test::elastic_rod(50, 1e-4);
  const double a = ok.solver.mpm_viscosity_linear + ok.solver.mpm_viscosity_extrema;
  const double dt_stable = h / (C * (std::sqrt(1.0 + a * a) + a));
  ok.solver.dt = 0.9 * dt_stable;
  const RodResult r = run_mpm(ok);
  BOOST_TEST(r.stats.at("dt_s") == 0.9 * dt_stable, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(r.stats.at("dt_stable_s") == dt_stable, boost::test_tools::tolerance(1e-12));
}
