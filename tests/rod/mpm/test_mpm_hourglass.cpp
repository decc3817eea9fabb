// The odd-even mode of the GIMP particles behind a composite shock and the hourglass control
// `solver.mpm_hourglass` (docs/mpm.md, "Odd-even mode"). Two particles whose shared domain corner
// lies inside a cell have the same weight gradients, so the grid does not see a stress difference
// between them; behind the composite shock of the rate-independent verification scene they keep
// different strains, and neighbouring particles alternate by about +-30 MPa around the 700 MPa
// plateau. The hourglass control shifts each inner corner toward evening that out.
#define BOOST_TEST_MODULE mpm_hourglass
#include <boost/test/unit_test.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "smawave/analysis/fronts.hpp"
#include "smawave/core/error.hpp"
#include "smawave/io/case.hpp"
#include "smawave/rod/run.hpp"
#include "mpm_test_util.hpp"

using namespace smawave;

namespace {

RodResult run_case(std::vector<std::string> sets) {
  sets.insert(sets.end(), {"output.plots=false", "output.profile_times_ms=[0.2]"});
  auto lc = io::load_case(std::string(SMAWAVE_SOURCE_DIR) + "/cases/verify_rate_independent.toml", sets);
  return run_rod(lc.scene);
}

double composite_speed(const RodResult& r) {
  auto lc = io::load_case(std::string(SMAWAVE_SOURCE_DIR) + "/cases/verify_rate_independent.toml",
                          {"solver.rod=\"mpm\"", "rod.cells=400"});
  return test::composite_speed_of(measure_waves(r.xt, lc.scene));
}

}  // namespace

BOOST_AUTO_TEST_CASE(hourglass_control_removes_the_odd_even_mode_behind_the_composite_shock) {
  const RodResult plain = run_case({"solver.rod=\"mpm\"", "rod.cells=400"});
  const RodResult hg = run_case({"solver.rod=\"mpm\"", "rod.cells=400", "solver.mpm_hourglass=0.35"});
  const double r0 = test::composite_ringing(plain), r1 = test::composite_ringing(hg);
  BOOST_REQUIRE(std::isfinite(r0));
  BOOST_REQUIRE(std::isfinite(r1));
  BOOST_TEST_MESSAGE("400 cells, ringing behind the composite shock: " << 100 * r0 << "% without, " << 100 * r1
                                                                       << "% with solver.mpm_hourglass = 0.35");
  BOOST_TEST(r0 > 0.10);  // the odd-even mode (17.9% at 400 cells, docs/mpm.md)
  BOOST_TEST(r1 < 0.02);
  // The shock keeps its exact speed, and the energy balances as well as without the control (the
  // shifts' stress power is counted as dissipated; this scene's audit is 0.86% off either way).
  auto ref = io::load_case(std::string(SMAWAVE_SOURCE_DIR) + "/cases/verify_rate_independent.toml",
                           {"solver.rod=\"reference\"", "solver.reference_segments=100", "output.plots=false"});
  const double exact = test::composite_speed_of(run_rod(ref.scene).exact_waves);
  const double c1 = composite_speed(hg);
  BOOST_TEST_MESSAGE("composite: exact " << exact << " m/s, MPM with hourglass control " << c1);
  BOOST_REQUIRE(std::isfinite(exact));
  BOOST_TEST(std::abs(c1 / exact - 1.0) < 0.005);
  BOOST_TEST_MESSAGE("energy balance error: " << plain.energy.back().balance_error << " without, "
                                                << hg.energy.back().balance_error << " with");
  BOOST_TEST(std::abs(hg.energy.back().balance_error) < std::abs(plain.energy.back().balance_error) + 1e-3);
}

BOOST_AUTO_TEST_CASE(hourglass_control_needs_gimp_and_musl) {
  const std::string path = std::string(SMAWAVE_SOURCE_DIR) + "/cases/verify_rate_independent.toml";
  BOOST_CHECK_THROW(io::load_case(path, {"solver.rod=\"mpm\"", "solver.mpm_hourglass=0.3", "solver.mpm_update=\"usl\""}),
                    InputError);
  BOOST_CHECK_THROW(io::load_case(path, {"solver.rod=\"mpm\"", "solver.mpm_hourglass=0.3", "solver.mpm_shape=\"bspline2\""}),
                    InputError);
  BOOST_CHECK_THROW(io::load_case(path, {"solver.rod=\"mpm\"", "solver.mpm_hourglass=0.8"}), InputError);
}
