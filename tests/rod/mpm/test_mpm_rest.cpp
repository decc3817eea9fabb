// solver.mpm_skip_rest (docs/mpm.md, "Particles at rest"): the passes skip the particles ahead of
// the first wave that have never left rest, and the run is the same as with every particle
// processed, for each update order, shape, loading kind, the hourglass control, a SUNDIALS point
// integrator per point and batched: profiles, gauges and x-t within 1e-9 of their largest value
// (what the skipped particles would have carried is below 1e-30 of the largest speed), the energy
// records likewise; and the skip does work: fewer updates made while the first wave is on its way,
// every update once it has reached the fixed end.
#define BOOST_TEST_MODULE mpm_rest
#include <boost/test/unit_test.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "smawave/core/history.hpp"
#include "smawave/rod/mpm.hpp"
#include "smawave/scene/scene.hpp"
#include "mpm_test_util.hpp"

using namespace smawave;

namespace {

using test::mpm_case;

double largest(const std::vector<double>& v) {
  double m = 0.0;
  for (double x : v) m = std::max(m, std::abs(x));
  return m;
}

// |a - b| <= tol * max |b| element by element (max |b| at least 1e-6: a field that is still 0 up to
// round-off, e.g. a profile at t = 0 or ahead of the waves, is compared in absolute terms).
void require_close(const std::vector<double>& a, const std::vector<double>& b, double tol) {
  BOOST_REQUIRE_EQUAL(a.size(), b.size());
  const double scale = std::max(largest(b), 1e-6);
  double worst = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) worst = std::max(worst, std::abs(a[k] - b[k]));
  BOOST_TEST(worst <= tol * scale, "largest difference " << worst << " against " << tol << " x " << scale);
}

void require_same_run(const RodResult& a, const RodResult& b) {
  constexpr double tol = 1e-9;
  BOOST_REQUIRE_EQUAL(a.profiles.size(), b.profiles.size());
  for (std::size_t k = 0; k < a.profiles.size(); ++k) {
    require_close(a.profiles[k].stress, b.profiles[k].stress, tol);
    require_close(a.profiles[k].velocity, b.profiles[k].velocity, tol);
    require_close(a.profiles[k].strain, b.profiles[k].strain, tol);
  }
  BOOST_REQUIRE_EQUAL(a.gauges.size(), b.gauges.size());
  for (std::size_t k = 0; k < a.gauges.size(); ++k) {
    BOOST_TEST(a.gauges[k].t == b.gauges[k].t);
    require_close(a.gauges[k].stress, b.gauges[k].stress, tol);
  }
  require_close(a.xt.stress, b.xt.stress, tol);
  BOOST_REQUIRE_EQUAL(a.energy.size(), b.energy.size());
  for (std::size_t k = 0; k < a.energy.size(); ++k) {
    const double W = std::max(std::abs(b.energy[k].external_work), 1e-300);
    BOOST_TEST(std::abs(a.energy[k].external_work - b.energy[k].external_work) <= tol * W);
    BOOST_TEST(std::abs(a.energy[k].kinetic - b.energy[k].kinetic) <= tol * W);
    BOOST_TEST(std::abs(a.energy[k].stored - b.energy[k].stored) <= tol * W);
    BOOST_TEST(std::abs(a.energy[k].dissipated - b.energy[k].dissipated) <= tol * W);
  }
  BOOST_TEST(a.stats.at("steps") == b.stats.at("steps"));
}

struct Variant {
  const char* name;
  const char* case_name;
  std::vector<std::string> sets;
  bool wave_reaches_wall;  // by the end of the run (then every particle is processed at the end)
  void (*edit)(Scene&) = nullptr;
};

const std::vector<Variant> variants = {
    {"Fig. 10, return map", "fig10_three_wave", {"rod.cells=300", "output.end_time_ms=0.15", "output.profile_times_ms=[0.1,0.15]"}, false},
    {"Fig. 10, arkode-dirk per point", "fig10_three_wave",
     {"rod.cells=400", "output.end_time_ms=0.1", "output.profile_times_ms=[0.1]", "solver.point_integrator=\"arkode-dirk\""}, false},
    {"Fig. 10, cvode-bdf batched", "fig10_three_wave",
     {"rod.cells=600", "output.end_time_ms=0.08", "output.profile_times_ms=[0.08]",
      "solver.point_integrator=\"cvode-bdf\"", "solver.point_batch=true"}, false},
    {"rate independent, hourglass, 2 threads", "verify_rate_independent",
     {"rod.cells=400", "output.end_time_ms=0.2", "output.profile_times_ms=[0.2]", "solver.threads=2"}, false},
    {"elastic, through the reflection", "verify_elastic", {"rod.cells=300"}, true},
    {"elastic, USL", "verify_elastic", {"rod.cells=300", "solver.mpm_update=\"usl\""}, true},
    {"elastic, USF, PIC", "verify_elastic", {"rod.cells=300", "solver.mpm_update=\"usf\"", "solver.mpm_pic=0.05"}, true},
    {"elastic, linear hats", "verify_elastic", {"rod.cells=300", "solver.mpm_shape=\"linear\""}, true},
    {"Fig. 15, B-spline, boundary node", "fig15_compression",
     {"rod.cells=300", "output.end_time_ms=0.15", "output.profile_times_ms=[0.15]", "solver.mpm_shape=\"bspline2\"",
      "solver.mpm_traction=\"boundary_node\""}, false},
    {"Fig. 15, layers", "fig15_compression",
     {"rod.cells=300", "output.end_time_ms=0.15", "output.profile_times_ms=[0.15]", "solver.mpm_traction=\"layers\""}, false},
    {"Fig. 10, velocity end", "fig10_three_wave", {"rod.cells=300", "output.end_time_ms=0.1", "output.profile_times_ms=[0.1]"}, false,
     test::velocity_end},
};

}  // namespace

BOOST_AUTO_TEST_CASE(skipping_the_particles_at_rest_gives_the_same_run) {
  for (const Variant& v : variants) {
    BOOST_TEST_CONTEXT(v.name) {
      Scene all = mpm_case(v.case_name, v.sets);
      if (v.edit) v.edit(all);
      all.solver.mpm_skip_rest = false;
      Scene skip = all;
      skip.solver.mpm_skip_rest = true;
      const RodResult a = run_mpm(skip), b = run_mpm(all);
      require_same_run(a, b);
      const double made = a.stats.at("particle_updates_active"), total = a.stats.at("particle_updates");
      BOOST_TEST(b.stats.at("particle_updates_active") == total);
      // Less work while the first wave is on its way (the rod ahead of it skipped).
      BOOST_TEST(made < (v.wave_reaches_wall ? 0.95 : 0.9) * total);
    }
  }
}

// At 100 K the thresholds of transformation are below zero (sigma_s0 + C_A (T - T0) < 0): a point
// at rest transforms by itself, rest is not a fixed point of the law, and nothing is skipped.
BOOST_AUTO_TEST_CASE(nothing_is_skipped_where_rest_is_not_still) {
  Scene all = mpm_case("fig10_three_wave", {"rod.cells=200", "output.end_time_ms=0.05", "output.profile_times_ms=[0.05]",
                                            "material.temperature_K=100"});
  all.solver.mpm_skip_rest = false;
  Scene skip = all;
  skip.solver.mpm_skip_rest = true;
  const RodResult a = run_mpm(skip), b = run_mpm(all);
  BOOST_TEST(a.stats.at("particle_updates_active") == a.stats.at("particle_updates"));
  require_same_run(a, b);
  // The stress at the fixed end, which no wave has reached by 0.05 ms, has changed by itself (the
  // reason; 240 MPa at 0.15 ms).
  BOOST_TEST(std::abs(b.profiles.back().stress.front()) > 1e6);
}
