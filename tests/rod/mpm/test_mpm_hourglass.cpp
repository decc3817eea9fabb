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
  // The hourglass control alone (c_X and the cell mixing off) against neither remedy.
  const RodResult plain = run_case({"solver.rod=\"mpm\"", "rod.cells=400", "solver.mpm_hourglass=0",
                                    "solver.mpm_viscosity_martensite=0", "solver.mpm_cell_mix=0"});
  const RodResult hg = run_case({"solver.rod=\"mpm\"", "rod.cells=400", "solver.mpm_hourglass=0.35",
                                 "solver.mpm_viscosity_martensite=0", "solver.mpm_cell_mix=0"});
  const double r0 = test::composite_ringing(plain), r1 = test::composite_ringing(hg);
  BOOST_REQUIRE(std::isfinite(r0));
  BOOST_REQUIRE(std::isfinite(r1));
  BOOST_TEST_MESSAGE("400 cells, ringing behind the composite shock: " << 100 * r0 << "% without, " << 100 * r1
                                                                       << "% with solver.mpm_hourglass = 0.35");
  BOOST_TEST(r0 > 0.10);  // the odd-even mode (17.9% at 400 cells, docs/mpm.md)
  // What is left is the grid-visible overshoot at the shock top that c_X removes (2.3% at 400
  // cells; with both, the defaults, below 2%: the_defaults_leave_no_ringing_...).
  BOOST_TEST(r1 < 0.05);
  BOOST_TEST(r1 < 0.25 * r0);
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
  // Not given: the default of the shape and update (0.35 with GIMP and MUSL, off otherwise).
  BOOST_TEST(io::load_case(path, {"solver.rod=\"mpm\""}).scene.solver.mpm_hourglass == 0.35);
  BOOST_TEST(io::load_case(path, {"solver.rod=\"mpm\"", "solver.mpm_update=\"usl\""}).scene.solver.mpm_hourglass == 0.0);
  BOOST_TEST(io::load_case(path, {"solver.rod=\"mpm\"", "solver.mpm_shape=\"bspline2\""}).scene.solver.mpm_hourglass == 0.0);
  // A purely elastic scene has no inelastic histories to even out: off, and refused when given.
  const std::string elastic = std::string(SMAWAVE_SOURCE_DIR) + "/cases/verify_elastic.toml";
  BOOST_TEST(io::load_case(elastic, {"solver.rod=\"mpm\""}).scene.solver.mpm_hourglass == 0.0);
  BOOST_CHECK_THROW(io::load_case(elastic, {"solver.rod=\"mpm\"", "solver.mpm_hourglass=0.35"}), InputError);
  // A typed edit of the shape takes the default of the new shape, unless it sets the control.
  const Scene gimp = io::load_case(path, {"solver.rod=\"mpm\""}).scene;
  BOOST_TEST(config::edit_scene(gimp, [](Scene& s) { s.solver.mpm_shape = MpmShape::linear; }, "test").solver.mpm_hourglass == 0.0);
  BOOST_CHECK_THROW(config::edit_scene(gimp, [](Scene& s) { s.solver.mpm_shape = MpmShape::linear; s.solver.mpm_hourglass = 0.3; }, "test"),
                    InputError);
}

BOOST_AUTO_TEST_CASE(the_defaults_leave_no_ringing_behind_the_composite_shock) {
  // Hourglass control and the martensite viscosity c_X together (the defaults): below 2% of the
  // jump at every resolution (docs/mpm.md, "Ringing behind a shock"; 0.1-0.6% measured from 200
  // to 3200 cells), and the exact composite speed.
  for (int cells : {200, 800}) {
    const RodResult r = run_case({"solver.rod=\"mpm\"", "rod.cells=" + std::to_string(cells)});
    const double ring = test::composite_ringing(r);
    BOOST_REQUIRE(std::isfinite(ring));
    BOOST_TEST_MESSAGE(cells << " cells, defaults: ringing " << 100 * ring << "%");
    BOOST_TEST(ring < 0.02);
  }
}

BOOST_AUTO_TEST_CASE(martensite_viscosity_acts_on_martensite_at_rest_only) {
  // c_X (solver.mpm_viscosity_martensite) damps only particles that are fully transformed and did
  // not flow in their last step: an elastic scene and one whose points never saturate (bilinear soft;
  // bilinear stiff, eps_m = 0.004, does) give the
  // same result bit for bit with and without it; behind the composite shock it is what removes the
  // grid-visible overshoot that the hourglass control leaves (docs/mpm.md, "Ringing behind a shock").
  for (const char* c : {"verify_elastic", "verify_bilinear_soft"}) {
    const Scene on = test::mpm_case(c, {"rod.cells=200"});
    const Scene off = test::mpm_case(c, {"rod.cells=200", "solver.mpm_viscosity_martensite=0"});
    const RodResult a = run_rod(on), b = run_rod(off);
    BOOST_REQUIRE_EQUAL(a.gauges.size(), b.gauges.size());
    for (std::size_t g = 0; g < a.gauges.size(); ++g) BOOST_TEST(a.gauges[g].stress == b.gauges[g].stress);
  }
  const double hg_only = test::composite_ringing(
      run_case({"solver.rod=\"mpm\"", "rod.cells=800", "solver.mpm_viscosity_martensite=0", "solver.mpm_cell_mix=0"}));
  const double both = test::composite_ringing(run_case({"solver.rod=\"mpm\"", "rod.cells=800", "solver.mpm_cell_mix=0"}));
  BOOST_TEST_MESSAGE("800 cells: ringing " << 100 * hg_only << "% with the hourglass control alone, " << 100 * both
                                           << "% with c_X too");
  BOOST_TEST(both < 0.02);
  BOOST_TEST(both < hg_only);
  const std::string path = std::string(SMAWAVE_SOURCE_DIR) + "/cases/verify_rate_independent.toml";
  BOOST_CHECK_THROW(io::load_case(path, {"solver.mpm_viscosity_martensite=-0.1"}), InputError);
}
