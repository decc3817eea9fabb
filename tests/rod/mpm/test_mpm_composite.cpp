// The MPM composite shock of the rate-independent verification scene (exact reference): where
// the ~1.9% deficit of its speed comes from (docs/validation.md, "MPM composite shocks and the
// artificial viscosity"). The load (700 MPa) lies 30 MPa below the yield stress (730 MPa); the
// MPM ringing behind the shock overshoots it and adds plastic strain that the exact solution
// does not have. With plasticity off (the backbone up to 700 MPa unchanged) the composite runs at
// the exact chord speed; so does it with the extrema-switched viscosity c_E, and with the
// defaults (c_E, the hourglass control and the martensite viscosity c_X, which remove the ringing).
#define BOOST_TEST_MODULE mpm_composite
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <string>
#include <vector>

#include "smawave/analysis/fronts.hpp"
#include "smawave/io/case.hpp"
#include "smawave/rod/run.hpp"
#include "mpm_test_util.hpp"

using namespace smawave;

namespace {

double composite_speed(const std::vector<std::string>& sets) {
  auto lc = io::load_case(std::string(SMAWAVE_SOURCE_DIR) + "/cases/verify_rate_independent.toml", sets);
  lc.scene.output.plots = false;
  const RodResult r = run_rod(lc.scene);
  return test::composite_speed_of(lc.scene.solver.rod == RodSolver::reference ? r.exact_waves
                                                                             : measure_waves(r.xt, lc.scene));
}

}  // namespace

BOOST_AUTO_TEST_CASE(composite_shock_speed_with_and_without_a_threshold_above_the_load) {
  const double exact = composite_speed({"solver.rod=\"reference\"", "solver.reference_segments=100"});
  // The central update alone: no extrema-switched viscosity, no hourglass control, no c_X, no cell
  // mixing.
  const std::vector<std::string> plain = {"solver.rod=\"mpm\"", "rod.cells=800", "solver.mpm_viscosity_extrema=0",
                                          "solver.mpm_hourglass=0", "solver.mpm_viscosity_martensite=0",
                                          "solver.mpm_cell_mix=0"};
  const double with_p = composite_speed(plain);
  std::vector<std::string> no_p_sets = plain;
  no_p_sets.push_back("physics.plasticity=false");
  const double no_p = composite_speed(no_p_sets);
  BOOST_TEST_MESSAGE("composite (c_E = 0): exact " << exact << " m/s, MPM " << with_p << " (plasticity on), "
                                                   << no_p << " (plasticity off)");
  BOOST_REQUIRE(std::isfinite(exact));
  // Without a threshold within reach of the ringing the MPM shock has the exact speed ...
  BOOST_TEST(std::abs(no_p / exact - 1.0) < 0.005);
  // ... with it the ringing adds plastic strain and the shock runs slow (-1.9%, c_E = 0).
  BOOST_TEST(with_p / exact - 1.0 < -0.01);
  // The extrema-switched viscosity alone (c_E = 0.5) damps the ringing where it is, next to
  // new extrema of the grid velocity, and the shock gets its exact speed back with the
  // plasticity on; so do the defaults.
  const double with_ce = composite_speed({"solver.rod=\"mpm\"", "rod.cells=800", "solver.mpm_hourglass=0",
                                          "solver.mpm_viscosity_martensite=0", "solver.mpm_cell_mix=0"});
  const double with_defaults = composite_speed({"solver.rod=\"mpm\"", "rod.cells=800"});
  BOOST_TEST_MESSAGE("composite with c_E = 0.5 alone: " << with_ce << " m/s, with the defaults " << with_defaults);
  BOOST_TEST(std::abs(with_ce / exact - 1.0) < 0.005);
  BOOST_TEST(std::abs(with_defaults / exact - 1.0) < 0.005);
}
