// solver.mpm_cell_mix (docs/mpm.md, "Ringing behind a shock"): the particles of one reference cell
// moved to their volume-weighted mean constitutive state after each update remove the odd-even
// particle mode behind the composite shock of the rate-independent verification scene (15-18% of
// the jump without it) and keep the energy audit. Its loaded end: test_mpm_loaded_end.
#define BOOST_TEST_MODULE mpm_cell_mix
#include <boost/test/unit_test.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "smawave/io/case.hpp"
#include "smawave/rod/mpm.hpp"
#include "smawave/scene/scene.hpp"
#include "mpm_test_util.hpp"

using namespace smawave;

namespace {

using test::mpm_case;

// The mixing alone: the defaults' own remedies (hourglass control, c_X) off.
RodResult ringing_run(int cells, double mix) {
  std::vector<std::string> sets = {"rod.cells=" + std::to_string(cells), "output.end_time_ms=0.2",
                                   "output.profile_times_ms=[0.2]"};
  sets.insert(sets.end(), test::kNoRemedies.begin(), test::kNoRemedies.end());
  sets.push_back("solver.mpm_cell_mix=" + std::to_string(mix));  // after kNoRemedies' 0
  return run_mpm(mpm_case("verify_rate_independent", sets));
}

}  // namespace

BOOST_AUTO_TEST_CASE(cell_mix_removes_the_odd_even_ringing_behind_the_composite_shock) {
  const double off = test::composite_ringing(ringing_run(200, 0.0));
  BOOST_REQUIRE(std::isfinite(off));
  BOOST_TEST_MESSAGE("composite ringing, 200 cells, mix 0: " << off * 100 << "%");
  BOOST_TEST(off > 0.10);  // the odd-even mode (15.9% measured)
  for (int cells : {200, 800}) {
    const RodResult r = ringing_run(cells, 1.0);
    const double on = test::composite_ringing(r);
    BOOST_REQUIRE(std::isfinite(on));
    BOOST_TEST_MESSAGE("composite ringing, " << cells << " cells, mix 1: " << on * 100 << "%");
    BOOST_TEST(on < 0.02);  // 0.34% / 0.70% measured
    // The audit closes: the stored energy the mixing removes is counted as dissipated.
    BOOST_TEST(std::abs(r.energy.back().balance_error) < 0.01);
    BOOST_TEST(r.stats.at("cell_mix_dissipated_J_per_m2") > 0.0);
  }
}
