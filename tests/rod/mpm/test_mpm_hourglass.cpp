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

// scripts/mpm/ringing.py DIR 0.2 380 700 0.6 0.98 on the profile at 0.2 ms: the largest
// deviation from the plateau (median) behind the shock (380 -> 700 MPa, running toward x = 0),
// from where the stress first reaches 700 MPa to x = 0.98 m, over the jump.
double ringing(const RodResult& r) {
  const Profile& pr = r.profiles.at(0);
  std::vector<double> zone;
  bool past_mid = false, reached = false;
  for (std::size_t k = 0; k < pr.x.size(); ++k) {
    const double x = pr.x[k], s = pr.stress[k] * 1e-6;
    if (x < 0.6 || x > 0.98) continue;
    past_mid = past_mid || s > 540.0;
    reached = reached || (past_mid && s >= 700.0);
    if (reached) zone.push_back(s);
  }
  BOOST_REQUIRE(zone.size() > 10);
  std::vector<double> sorted = zone;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  const double plateau = sorted[sorted.size() / 2];
  double dev = 0.0;
  for (double s : zone) dev = std::max(dev, std::abs(s - plateau));
  return dev / 320.0;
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
  const double r0 = ringing(plain), r1 = ringing(hg);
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
