// The MPM step's threads (src/rod/mpm/team.hpp, internal): the chunks by the lanes' shares cover
// the items once whatever the shares, the shares move toward the faster lane, every unit of a
// stress pass is taken exactly once however the lanes steal, the barrier lets no lane run ahead,
// and a lane's exception comes back from run(). (That the rod's results do not depend on any of
// it is test_mpm_threads.)
#define BOOST_TEST_MODULE mpm_team
#include <boost/test/unit_test.hpp>

#include <atomic>
#include <chrono>
#include <cstddef>
#include <stdexcept>
#include <thread>
#include <vector>

#include "../../../src/rod/mpm/team.hpp"

using smawave::mpm::Team;

namespace {
// Lane t's items [a, b) of N cover [0, N) in order, each once.
void check_partition(const Team& team, int T, std::size_t N) {
  std::size_t next = 0;
  for (int t = 0; t < T; ++t) {
    const auto [a, b] = team.share_range(t, T, N);
    BOOST_TEST(a == next);
    BOOST_TEST(b >= a);
    next = b;
  }
  BOOST_TEST(next == N);
}
}  // namespace

BOOST_AUTO_TEST_CASE(shares_follow_the_faster_lane_and_always_partition) {
  Team team;
  team.set_threads(2);
  team.rebalance(2);  // the first call: equal shares
  check_partition(team, 2, 16000);
  BOOST_TEST(team.share_range(0, 2, 16000).second == 8000u);
  // Lane 0 twice as slow per particle: its share falls toward 1/3, step by step.
  double last = 0.5;
  for (int step = 0; step < 20; ++step) {
    const auto [a0, b0] = team.share_range(0, 2, 16000);
    const auto [a1, b1] = team.share_range(1, 2, 16000);
    team.lane(0).items = b0 - a0;
    team.lane(0).busy = 2.0 * static_cast<double>(b0 - a0);
    team.lane(1).items = b1 - a1;
    team.lane(1).busy = 1.0 * static_cast<double>(b1 - a1);
    team.rebalance(2);
    const double share0 = static_cast<double>(team.share_range(0, 2, 16000).second) / 16000.0;
    BOOST_TEST(share0 <= last + 1e-12);
    last = share0;
    for (std::size_t N : {0u, 1u, 7u, 128u, 16000u}) check_partition(team, 2, N);
  }
  BOOST_TEST(last > 0.30);
  BOOST_TEST(last < 0.36);
  // Nothing measured (a step with an empty chunk): the shares stay.
  team.lane(0).items = 0;
  team.rebalance(2);
  BOOST_TEST(static_cast<double>(team.share_range(0, 2, 16000).second) / 16000.0 == last, boost::test_tools::tolerance(1e-12));
}

BOOST_AUTO_TEST_CASE(every_unit_is_taken_once_however_the_lanes_steal) {
  for (int T : {2, 3}) {
    Team team;
    team.set_threads(T);
    for (std::size_t align : {1u, 2u}) {
      // 40 blocks from block 4 on, the costs skewed to the top (a front near the loaded end).
      std::vector<double> cost(44, 1.0);
      for (std::size_t b = 30; b < 44; ++b) cost[b] = 20.0;
      for (int pass = 0; pass < 5; ++pass) {
        team.plan_units(T, cost, align, 4);
        std::vector<std::atomic<int>> hits(44);
        team.run(T, [&](int t, int lanes) {
          team.sync(t, lanes);
          for (;;) {
            const auto [b0, b1] = team.next_unit(t);
            if (b0 >= b1) break;
            for (std::size_t b = b0; b < b1; ++b) hits[b].fetch_add(1);
            // Lane 0 slow: the others run dry and steal from it.
            if (t == 0) std::this_thread::sleep_for(std::chrono::microseconds(200));
          }
        });
        for (std::size_t b = 0; b < 44; ++b) BOOST_TEST(hits[b].load() == (b < 4 ? 0 : 1));
      }
    }
  }
}

// One job of T lanes, `rounds` rounds of two barriers each: true if every lane arrived every round
// and no lane was ever past the round after the one all had reached.
static bool lockstep_job(Team& team, int T, int rounds) {
  std::atomic<int> arrived{0};
  std::atomic<bool> ahead{false};
  team.run(T, [&](int t, int lanes) {
    for (int r = 0; r < rounds; ++r) {
      arrived.fetch_add(1);
      team.sync(t, lanes);
      // Every lane has arrived at round r; none can be past round r + 1 yet.
      const int n = arrived.load();
      if (n < (r + 1) * lanes || n > (r + 2) * lanes) ahead.store(true);
      team.sync(t, lanes);
    }
  });
  return arrived.load() == rounds * T && !ahead.load();
}

BOOST_AUTO_TEST_CASE(the_barrier_lets_no_lane_run_ahead) {
  for (int T : {2, 3}) {
    Team team;
    team.set_threads(T);
    // (Three threads on a 2-core machine: a barrier waits for a time slice, ~50 us.)
    const int kRounds = T == 2 ? 20000 : 500;
    for (int job = 0; job < 3; ++job) BOOST_TEST(lockstep_job(team, T, kRounds));
  }
}

// Each lane counts its barriers: a lane that sat out jobs of fewer lanes (or a job with another
// number of barriers) joins the next one at its start, and no lane runs ahead of it.
BOOST_AUTO_TEST_CASE(a_lane_that_sat_out_jobs_joins_the_next) {
  Team team;
  team.set_threads(3);
  for (int job = 0; job < 12; ++job) BOOST_TEST(lockstep_job(team, job % 3 == 2 ? 3 : 2, 1 + job % 4));
}

BOOST_AUTO_TEST_CASE(a_lanes_exception_comes_back_from_run) {
  Team team;
  team.set_threads(2);
  BOOST_CHECK_THROW(team.run(2,
                             [&](int t, int lanes) {
                               team.sync(t, lanes);
                               if (t == 1) throw std::runtime_error("lane 1");
                             }),
                    std::runtime_error);
  // The team still runs jobs afterwards.
  std::atomic<int> ran{0};
  team.run(2, [&](int, int) { ran.fetch_add(1); });
  BOOST_TEST(ran.load() == 2);
}
