// solver.threads (docs/mpm.md, "Threads"): the MPM particle passes on several threads give the same
// run as one thread, bit for bit: profiles, gauges, x-t field, energy records and every statistic
// except the clocks, for each update order, shape, loading kind, the hourglass control, the cell
// mix, a SUNDIALS point integrator per point and two batched. A point that fails on another thread
// than the caller's is the same solver failure as on one thread, never a crash.
#define BOOST_TEST_MODULE mpm_threads
#include <boost/test/unit_test.hpp>

#include <map>
#include <string>
#include <vector>

#include "smawave/core/error.hpp"
#include "smawave/core/history.hpp"
#include "smawave/io/case.hpp"
#include "smawave/rod/mpm.hpp"
#include "smawave/scene/scene.hpp"
#include "mpm_test_util.hpp"

using namespace smawave;

namespace {

using test::mpm_case;

// Every number of a run but its clocks and its thread count.
std::map<std::string, double> stats_without_clocks(const RodResult& r) {
  std::map<std::string, double> s = r.stats;
  for (const char* k : {"cpu_s", "wall_s", "particle_updates_per_s", "threads"}) s.erase(k);
  return s;
}

void require_same_run(const RodResult& a, const RodResult& b) {
  BOOST_REQUIRE_EQUAL(a.profiles.size(), b.profiles.size());
  for (std::size_t k = 0; k < a.profiles.size(); ++k) {
    BOOST_TEST(a.profiles[k].stress == b.profiles[k].stress);
    BOOST_TEST(a.profiles[k].velocity == b.profiles[k].velocity);
    BOOST_TEST(a.profiles[k].strain == b.profiles[k].strain);
  }
  BOOST_REQUIRE_EQUAL(a.gauges.size(), b.gauges.size());
  for (std::size_t k = 0; k < a.gauges.size(); ++k) {
    BOOST_TEST(a.gauges[k].t == b.gauges[k].t);
    BOOST_TEST(a.gauges[k].stress == b.gauges[k].stress);
  }
  BOOST_TEST(a.xt.stress == b.xt.stress);
  BOOST_REQUIRE_EQUAL(a.energy.size(), b.energy.size());
  for (std::size_t k = 0; k < a.energy.size(); ++k) {
    BOOST_TEST(a.energy[k].external_work == b.energy[k].external_work);
    BOOST_TEST(a.energy[k].dissipated == b.energy[k].dissipated);
    BOOST_TEST(a.energy[k].hypoelastic == b.energy[k].hypoelastic);
    BOOST_TEST(a.energy[k].stored == b.energy[k].stored);
    BOOST_TEST(a.energy[k].kinetic == b.energy[k].kinetic);
  }
  BOOST_TEST((stats_without_clocks(a) == stats_without_clocks(b)));
}

struct Variant {
  const char* name;
  const char* case_name;
  std::vector<std::string> sets;
  void (*edit)(Scene&) = nullptr;
};

const std::vector<Variant> variants = {
    {"Fig. 10, return map", "fig10_three_wave", {"rod.cells=300", "output.end_time_ms=0.15", "output.profile_times_ms=[0.1,0.15]"}},
    {"Fig. 10, arkode-erk per point", "fig10_three_wave",
     {"rod.cells=100", "output.end_time_ms=0.1", "output.profile_times_ms=[0.1]", "solver.point_integrator=\"arkode-erk\""}},
    // Batched: a group of 128 particles per batch (cvode-bdf 256), with its own integrator; 1200
    // particles: 10 groups (5).
    {"Fig. 10, arkode-dirk batched", "fig10_three_wave",
     {"rod.cells=600", "output.end_time_ms=0.08", "output.profile_times_ms=[0.08]",
      "solver.point_integrator=\"arkode-dirk\"", "solver.point_batch=true"}},
    {"Fig. 10, cvode-bdf batched", "fig10_three_wave",
     {"rod.cells=600", "output.end_time_ms=0.08", "output.profile_times_ms=[0.08]",
      "solver.point_integrator=\"cvode-bdf\"", "solver.point_batch=true"}},
    {"rate independent, hourglass", "verify_rate_independent",
     {"rod.cells=200", "output.end_time_ms=0.2", "output.profile_times_ms=[0.2]", "solver.mpm_hourglass=0.35"}},
    {"rate independent, cell mix", "verify_rate_independent",
     {"rod.cells=200", "output.end_time_ms=0.2", "output.profile_times_ms=[0.2]", "solver.mpm_cell_mix=1"}},
    {"elastic, USL", "verify_elastic", {"rod.cells=300", "solver.mpm_update=\"usl\""}},
    {"elastic, USF, PIC", "verify_elastic", {"rod.cells=300", "solver.mpm_update=\"usf\"", "solver.mpm_pic=0.05"}},
    {"elastic, linear hats", "verify_elastic", {"rod.cells=300", "solver.mpm_shape=\"linear\""}},
    {"Fig. 15, B-spline, boundary node", "fig15_compression",
     {"rod.cells=300", "solver.mpm_shape=\"bspline2\"", "solver.mpm_traction=\"boundary_node\""}},
    {"Fig. 15, layers", "fig15_compression", {"rod.cells=300", "solver.mpm_traction=\"layers\""}},
    {"bilinear soft, USF, quadratic viscosity", "verify_bilinear_soft",
     {"rod.cells=300", "solver.mpm_update=\"usf\"", "solver.mpm_viscosity_quadratic=1"}},
    {"Fig. 10, velocity end", "fig10_three_wave", {"rod.cells=300", "output.end_time_ms=0.1", "output.profile_times_ms=[0.1]"},
     test::velocity_end},
};

}  // namespace

BOOST_AUTO_TEST_CASE(threads_give_the_same_run_bit_for_bit) {
  for (const Variant& v : variants) {
    BOOST_TEST_CONTEXT(v.name) {
      Scene one = mpm_case(v.case_name, v.sets);
      if (v.edit) v.edit(one);
      const RodResult a = run_mpm(one);
      for (int threads : {2, 3}) {
        Scene s = one;
        s.solver.threads = threads;
        const RodResult b = run_mpm(s);
        BOOST_TEST(b.stats.at("threads") == threads);
        require_same_run(a, b);
      }
    }
  }
}

// A return map allowed one sub-step and one iteration fails on the first point that flows; on two
// threads that point may be the other thread's: the same SolverError, nothing half-done.
BOOST_AUTO_TEST_CASE(a_point_failure_on_another_thread_is_the_same_solver_failure) {
  Scene one = mpm_case("fig10_three_wave", {"rod.cells=200", "output.end_time_ms=0.1", "output.profile_times_ms=[0.1]",
                                         "solver.max_substeps=1", "solver.max_iters=1"});
  std::string serial;
  try {
    run_mpm(one);
  } catch (const SolverError& e) {
    serial = e.what();
  }
  BOOST_REQUIRE(!serial.empty());
  for (int threads : {2, 3}) {
    Scene s = one;
    s.solver.threads = threads;
    std::string parallel;
    try {
      run_mpm(s);
    } catch (const SolverError& e) {
      parallel = e.what();
    }
    BOOST_TEST(parallel == serial);
  }
}

BOOST_AUTO_TEST_CASE(the_thread_count_is_checked_at_load) {
  for (const char* bad : {"solver.threads=0", "solver.threads=257", "solver.threads=1.5"})
    BOOST_CHECK_THROW(mpm_case("verify_elastic", {bad}), InputError);
  BOOST_TEST(mpm_case("verify_elastic", {"solver.threads=256"}).solver.threads == 256);
}
