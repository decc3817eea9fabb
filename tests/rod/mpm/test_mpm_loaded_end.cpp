// The stress at the loaded end of the MPM rod: the particles within one cell of x = L carry the
// applied traction (within 2%) once the load has been held for L / (100 C_A), on a compression
// (the elastic verification rod under -100 MPa) and a tension scene (bilinear soft, 450 MPa, a
// transformation front leaving the end), and behind composite shocks in both. Without the
// defaults' ringing remedies (hourglass control, c_X) the odd-even mode in a shock's wake reaches
// the end: 3.9-6.8% at 2000 cells (docs/mpm.md, "Loaded end"). The default surface traction
// (the force at the rod's end, mapped with the hats) is in equilibrium with a uniform stress up to
// the last particle; the layer traction of eq. (48) leaves a one-particle boundary layer (docs/mpm.md,
// "Loaded end").
#define BOOST_TEST_MODULE mpm_loaded_end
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
using test::kNoRemedies;

namespace {

// Largest |sigma - traction| / |traction| over the particles of the last cell once the (step)
// load has been held for L / (100 C_A), to 0.03 ms.
double end_error(const std::string& case_name, int cells, const std::vector<std::string>& extra = {}) {
  std::vector<std::string> sets = {"rod.cells=" + std::to_string(cells), "output.plots=false",
                                   "solver.rod=\"mpm\"", "output.end_time_ms=0.03",
                                   "output.profile_times_ms=[0.03]"};
  // Gauges on the two particles of the last cell (reference positions L - h/4, L - 3h/4).
  const double h = 1.0 / cells;
  sets.push_back("output.gauges_m=[" + std::to_string(1.0 - 0.75 * h) + "," +
                 std::to_string(1.0 - 0.25 * h) + "]");
  sets.insert(sets.end(), extra.begin(), extra.end());
  const Scene s =
      io::load_case(std::string(SMAWAVE_SOURCE_DIR) + "/cases/" + case_name + ".toml", sets).scene;
  BOOST_REQUIRE(s.rod.length == 1.0);
  const RodResult r = run_mpm(s);
  const double hold = s.rod.length / (100.0 * std::sqrt(s.material.E_A / s.rod.density));
  const double load = s.loading.history.value(0.0);
  double worst = 0.0;
  for (const auto& g : r.gauges)
    for (std::size_t k = 0; k < g.t.size(); ++k)
      if (g.t[k] >= hold) worst = std::max(worst, std::abs(g.stress[k] - load) / std::abs(load));
  BOOST_TEST_MESSAGE(case_name << ", " << cells << " cells: worst end error " << worst * 100 << "% after "
                               << hold * 1e6 << " us");
  return worst;
}

}  // namespace

BOOST_AUTO_TEST_CASE(the_last_cell_carries_the_traction_in_compression_and_tension) {
  BOOST_TEST(end_error("verify_elastic", 2000, {"loading.values_MPa=[-100.0]"}) < 0.02);
  BOOST_TEST(end_error("verify_bilinear_soft", 2000) < 0.02);
  // Behind composite shocks: compression (Fig. 15, -1700 MPa) and tension (the rate-independent
  // scene, 700 MPa): 1.05% and 0.87% with the defaults (docs/mpm.md, "Loaded end").
  BOOST_TEST(end_error("fig15_compression", 2000) < 0.02);
  BOOST_TEST(end_error("verify_rate_independent", 2000) < 0.02);
}

BOOST_AUTO_TEST_CASE(without_the_ringing_remedies_the_odd_even_mode_reaches_the_end) {
  // Fig. 17 (compression, 500 1/s): the two particles of the last cell 6.8% off the load
  // without the hourglass control and c_X (the odd-even mode behind the shock, docs/mpm.md);
  // the rate-independent scene in tension at 4000 cells 3.55%.
  BOOST_TEST(end_error("fig17_rate_500", 2000, kNoRemedies) > 0.04);
  BOOST_TEST(end_error("fig17_rate_500", 2000) < 0.02);
  BOOST_TEST(end_error("verify_rate_independent", 4000, kNoRemedies) > 0.02);
}

BOOST_AUTO_TEST_CASE(cell_mix_evens_out_the_last_cell_too) {
  // solver.mpm_cell_mix = 1, the other remedy of the odd-even mode (docs/mpm.md, "Cell-state
  // mixing"), without the defaults' remedies: Fig. 15 compression 3.9% -> 1.4% at 2000 cells.
  std::vector<std::string> mix = kNoRemedies;
  mix.push_back("solver.mpm_cell_mix=1");
  BOOST_TEST(end_error("fig15_compression", 2000, mix) < 0.02);
  BOOST_TEST(end_error("fig15_compression", 2000, kNoRemedies) > 0.03);
}

BOOST_AUTO_TEST_CASE(the_layer_traction_leaves_a_boundary_layer) {
  // What the test above would see with eq. (48) over one cell layer: the last particle reads a
  // fraction of the load.
  BOOST_TEST(end_error("verify_elastic", 2000, {"loading.values_MPa=[-100.0]", "solver.mpm_traction=\"layers\""}) > 0.2);
  BOOST_TEST(end_error("fig15_compression", 2000, {"solver.mpm_traction=\"layers\""}) > 0.2);
}
