// Front analysis on synthetic x-t fields whose answers are known: plateau levels of smeared
// fronts, the reflected increment read at the wall, and the speed of a level crossing.
#define BOOST_TEST_MODULE fronts
#include <boost/test/unit_test.hpp>

#include <algorithm>
#include <cmath>

#include "smawave/analysis/fronts.hpp"
#include "smawave/material/model.hpp"
#include "tension_scene.hpp"

using namespace smawave;

namespace {

// A ramp of width w from `lo` (x < c - w/2) to `hi` (x > c + w/2).
double ramp(double x, double c, double w, double lo, double hi) {
  const double s = std::clamp((x - (c - 0.5 * w)) / w, 0.0, 1.0);
  return lo + (hi - lo) * s;
}

using test::tension_scene;

std::vector<double> grid(int n) {
  std::vector<double> x(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) x[static_cast<std::size_t>(i)] = (i + 0.5) / n;
  return x;
}

}  // namespace

BOOST_AUTO_TEST_CASE(levels_of_a_smeared_front_are_its_plateaus) {
  // A short 480 MPa plateau at the wall (a reflection 6 cm old), a 3 cm ramp down to 380 MPa,
  // and a 700 MPa front further on. The greedy plateau takes in the ramp's foot (up to 4% of
  // the peak = 28 MPa): its mean is pulled about 1.7 MPa toward 380; its median is 480.
  const auto x = grid(800);
  std::vector<double> s;
  for (double xi : x) s.push_back(xi < 0.4 ? ramp(xi, 0.075, 0.03, 480e6, 380e6) : ramp(xi, 0.6, 0.03, 380e6, 700e6));
  const auto f = find_fronts(x, s, 700e6);
  BOOST_REQUIRE_EQUAL(f.size(), 2u);
  BOOST_TEST(std::abs(f[0].ahead - 480e6) < 0.3e6, "wall plateau " << f[0].ahead);
  BOOST_TEST(std::abs(f[0].behind - 380e6) < 0.3e6, "middle plateau " << f[0].behind);
  BOOST_TEST(std::abs(f[0].x - 0.075) < 0.005);
  BOOST_TEST(std::abs(f[1].behind - 700e6) < 0.3e6);
}

BOOST_AUTO_TEST_CASE(reflected_increment_is_the_wall_plateau) {
  // Incident 380 MPa step at c1 from the loaded end; at the wall it reflects as a broad ramp
  // (width 0.15 m, as an MPM rod smears a slow transformation front) raising the wall to
  // 480 MPa and running back at 750 m/s; a 900 MPa front follows far behind.
  const Scene sc = tension_scene();
  const double c1 = std::sqrt(sc.material.E_A / sc.rod.density);
  XTField xt;
  xt.x = grid(200);
  const double t_hit = 1.0 / c1, T = 0.55e-3;
  for (int k = 0; k <= 120; ++k) xt.t.push_back(T * k / 120);
  for (double t : xt.t)
    for (double x : xt.x) {
      double s = x > 1.0 - c1 * t ? 380e6 : 0.0;
      if (t > t_hit) s = ramp(x, 750.0 * (t - t_hit), 0.15, 480e6, 380e6);
      if (x > 1.0 - 930.0 * t) s = 900e6;
      xt.stress.push_back(s);
    }
  const auto waves = measure_waves(xt, sc);
  const Reflection r = measure_reflection(xt, waves, sc);
  BOOST_REQUIRE(r.present);
  BOOST_TEST(std::abs(r.incident - 380e6) < 2e6);
  BOOST_TEST(std::abs(r.reflected_increment - 100e6) < 2e6, "increment " << r.reflected_increment);
}

BOOST_AUTO_TEST_CASE(level_crossing_speed_of_a_fan) {
  // A centred fan from 860 MPa (trailing edge 800 m/s) to 1000 MPa (leading edge 1000 m/s)
  // running toward the wall from x = 1 at t = 0: no plateau behind its head that a front
  // tracker could bound, but its mid level 930 MPa moves at 900 m/s.
  XTField xt;
  xt.x = grid(400);
  for (int k = 1; k <= 60; ++k) xt.t.push_back(3e-4 * k / 60);
  for (double t : xt.t)
    for (double x : xt.x) {
      const double c = (1.0 - x) / t;  // speed of the characteristic through x
      double s = 0.0;
      if (c <= 800.0) s = 1000e6;
      else if (c <= 1000.0) s = 1000e6 - 140e6 * (c - 800.0) / 200.0;
      xt.stress.push_back(c <= 1000.0 ? s : 380e6);
    }
  const auto lt = track_level(xt, 930e6, 1.0, 0.0, -900.0, 3e-4);
  BOOST_REQUIRE(lt.has_value());
  BOOST_TEST(std::abs(lt->speed - 900.0) < 9.0, "speed " << lt->speed);
  BOOST_TEST(lt->samples >= 40);
  // The level does not move toward the loaded end: asking for that direction finds nothing.
  BOOST_TEST(!track_level(xt, 930e6, 0.0, 0.0, 900.0, 3e-4).has_value());
}
