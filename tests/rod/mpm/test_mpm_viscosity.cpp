// The MPM artificial viscosity's defaults (docs/mpm.md, "Quadratic viscosity"): c_L = 0.07 and
// c_Q = 8 for MUSL and USF, round 1's c_L = 0.1 without a quadratic term for USL (scene.hpp), as
// the loader gives them; and what session 9's defaults are for: the overshoot at the top of the
// rate-dependent composite shocks of Fig. 17, 8-10 % of the jump at 800 cells with session 8's.
#define BOOST_TEST_MODULE mpm_viscosity
#include <boost/test/unit_test.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "mpm_test_util.hpp"
#include "smawave/config/case.hpp"
#include "smawave/core/error.hpp"
#include "smawave/rod/run.hpp"

using namespace smawave;

BOOST_AUTO_TEST_CASE(the_viscosity_defaults_follow_the_update_order) {
  const Scene musl = test::mpm_case("verify_elastic", {});
  BOOST_TEST(musl.solver.mpm_viscosity_linear == SolverOptions::kDefaultViscosityLinear);
  BOOST_TEST(musl.solver.mpm_viscosity_quadratic == SolverOptions::kDefaultViscosityQuadratic);
  const Scene usf = test::mpm_case("verify_elastic", {"solver.mpm_update=\"usf\""});
  BOOST_TEST(usf.solver.mpm_viscosity_quadratic == SolverOptions::kDefaultViscosityQuadratic);
  const Scene usl = test::mpm_case("verify_elastic", {"solver.mpm_update=\"usl\""});
  BOOST_TEST(usl.solver.mpm_viscosity_linear == SolverOptions::kUslViscosityLinear);
  BOOST_TEST(usl.solver.mpm_viscosity_quadratic == 0.0);
  // A value the case gives is kept, whatever the update order.
  const Scene given = test::mpm_case("verify_elastic", {"solver.mpm_update=\"usl\"", "solver.mpm_viscosity_quadratic=2"});
  BOOST_TEST(given.solver.mpm_viscosity_quadratic == 2.0);
  BOOST_TEST(given.solver.mpm_viscosity_linear == SolverOptions::kUslViscosityLinear);
  // A typed edit that switches the update order takes the keys at their defaults along, and leaves
  // an edited key alone.
  const Scene e1 = config::edit_scene(musl, [](Scene& s) { s.solver.mpm_update = MpmUpdate::usl; }, "test");
  BOOST_TEST(e1.solver.mpm_viscosity_linear == SolverOptions::kUslViscosityLinear);
  BOOST_TEST(e1.solver.mpm_viscosity_quadratic == 0.0);
  const Scene e2 = config::edit_scene(musl, [](Scene& s) {
    s.solver.mpm_update = MpmUpdate::usl;
    s.solver.mpm_viscosity_quadratic = 1.0;
  }, "test");
  BOOST_TEST(e2.solver.mpm_viscosity_quadratic == 1.0);
  BOOST_TEST(e2.solver.mpm_viscosity_linear == SolverOptions::kUslViscosityLinear);
  // And back: USL's values are that order's defaults.
  const Scene e3 = config::edit_scene(usl, [](Scene& s) { s.solver.mpm_update = MpmUpdate::musl; }, "test");
  BOOST_TEST(e3.solver.mpm_viscosity_quadratic == SolverOptions::kDefaultViscosityQuadratic);
  BOOST_CHECK_THROW(test::mpm_case("verify_elastic", {"solver.mpm_viscosity_quadratic=-1"}), InputError);
}

BOOST_AUTO_TEST_CASE(the_defaults_leave_no_overshoot_behind_the_fig17_shocks) {
  // Fig. 17 at 500 and 2100 1/s (-496 / -528 -> -1200 MPa), 800 cells, the six instants of
  // docs/mpm.md's scan (scripts/mpm/ringing_scan.sh): with session 8's defaults the particle at
  // the shock's top overshot by up to 8.1 % (500 1/s) and 9.5 % (2100 1/s), at the instants where it
  // crosses a node (which instants depends on the steps, so the run is the scan's). Now c_Q, the
  // hourglass control's spike-aware depth and the cell mixing together: below 2 % (docs/mpm.md
  // "Quadratic viscosity"). Without any remedy of the odd-even mode and with round 1's viscosity
  // (c_L = 0.1, c_Q = 0), far above.
  const std::vector<double> t_ms = {0.2, 0.22, 0.24, 0.25, 0.26, 0.28};
  auto worst = [&](const char* scene, double ahead, std::vector<std::string> extra) {
    extra.insert(extra.end(), {"rod.cells=800", "output.end_time_ms=0.28",
                               "output.profile_times_ms=[0.2, 0.22, 0.24, 0.25, 0.26, 0.28]"});
    const RodResult r = run_rod(test::mpm_case(scene, extra));
    double w = 0.0;
    for (double t : t_ms) {
      const double ring = test::shock_ringing(r, t * 1e-3, ahead, -1200e6, 0.55, 0.98);
      BOOST_REQUIRE(std::isfinite(ring));
      w = std::max(w, ring);
    }
    return w;
  };
  const double at500 = worst("fig17_rate_500", -496e6, {});
  const double at2100 = worst("fig17_rate_2100", -528e6, {});
  std::vector<std::string> none = test::kNoRemedies;
  none.insert(none.end(), {"solver.mpm_viscosity_linear=0.1", "solver.mpm_viscosity_quadratic=0"});
  const double bare = worst("fig17_rate_500", -496e6, none);
  BOOST_TEST_MESSAGE("Fig. 17, 800 cells, worst of six instants: ringing " << 100 * at500 << "% (500 1/s) and "
                     << 100 * at2100 << "% (2100 1/s) with the defaults, " << 100 * bare
                     << "% at 500 1/s without the remedies");
  BOOST_TEST(at500 < 0.02);
  BOOST_TEST(at2100 < 0.02);
  BOOST_TEST(bare > 0.04);
}
