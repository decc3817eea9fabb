// The output-sampling rule (core/sampling.hpp) and the clocks (core/clock.hpp).
#include <boost/test/unit_test.hpp>

#include <map>
#include <string>

#include "smawave/core/clock.hpp"
#include "smawave/core/fields.hpp"
#include "smawave/core/sampling.hpp"

using namespace smawave;

BOOST_AUTO_TEST_CASE(uniform_times_are_the_multiples_up_to_the_end) {
  // 3 x 0.1 is 0.30000000000000004 in floating point: the last multiple is within round-off of T
  // and becomes T itself.
  const auto v = uniform_times(0.1, 0.3);
  BOOST_REQUIRE_EQUAL(v.size(), 4u);
  BOOST_TEST(v.front() == 0.0);
  BOOST_TEST(v[1] == 0.1);
  BOOST_TEST(v.back() == 0.3);
  // An interval that does not divide T: the last time is the last multiple below T.
  const auto w = uniform_times(0.25, 1.1);
  BOOST_REQUIRE_EQUAL(w.size(), 5u);
  BOOST_TEST(w.back() == 1.0);
  for (double t : uniform_times(1e-6, 3e-4)) BOOST_TEST((t >= 0.0 && t <= 3e-4));
}

BOOST_AUTO_TEST_CASE(default_intervals) {
  BOOST_TEST(xt_interval(0.0, 0.3) == 0.3 / 300.0);
  BOOST_TEST(xt_interval(0.002, 0.3) == 0.002);
  BOOST_TEST(gauge_interval(0.001, 0.3) == 0.3 / 1000.0);
  BOOST_TEST(gauge_interval(1e-5, 0.3) == 1e-5);
}

BOOST_AUTO_TEST_CASE(field_schedule_follows_the_rule) {
  const auto rule = uniform_times(0.1, 0.3);
  const auto f = FieldSchedule(0.1, 0.3).times();  // without t = 0
  BOOST_REQUIRE_EQUAL(f.size() + 1, rule.size());
  for (std::size_t k = 0; k < f.size(); ++k) BOOST_TEST(f[k] == rule[k + 1]);
}

BOOST_AUTO_TEST_CASE(run_clock_writes_cpu_and_wall) {
  const RunClock clock;
  volatile double x = 0.0;
  for (int i = 0; i < 2000000; ++i) x = x + 1e-9 * i;
  std::map<std::string, double> stats;
  const double cpu = clock.write(stats);
  BOOST_TEST(stats.at("cpu_s") == cpu);
  BOOST_TEST(cpu > 0.0);
  BOOST_TEST(stats.at("wall_s") > 0.0);
}
