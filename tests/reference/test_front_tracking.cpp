// Front tracking on polygons: elastic wave and exact doubling at the fixed end, two waves on a
// softening curve, the loading step and the overtaking, eq. (74) on the trilinear curve,
// unloading validity, and the measured convergence order of arrival times.
#define BOOST_TEST_MODULE reference_verification
#include <boost/test/unit_test.hpp>

#include <cmath>

#include "print_stage.hpp"
#include <cstdio>

#include "smawave/core/error.hpp"
#include "smawave/material/params.hpp"
#include "smawave/reference/front_tracking.hpp"

using namespace smawave;
using namespace smawave::reference;
namespace tt = boost::test_tools;

namespace {
constexpr double rho = 6450.0;

TrackingProblem step_problem(std::vector<double> t, std::vector<double> v, double end) {
  TrackingProblem p;
  p.density = rho;
  p.step_times = std::move(t);
  p.step_values = std::move(v);
  p.end_time = end;
  return p;
}

Curve niti_backbone() {
  return rate_independent_backbone(preset("niti-tension"), Physics{}, {380e6, 552e6, 730e6}, 2.5e9,
                                   0.5, 4000);
}
}  // namespace

BOOST_AUTO_TEST_CASE(elastic_rod_one_wave_and_exact_doubling) {
  const double E = 53453e6, C = std::sqrt(E / rho);
  const Curve c = elastic_curve(E, 0.05);
  auto p = step_problem({0.0}, {150e6}, 1.5 / C);
  p.sample_times = {0.5 / C, 1.5 / C};
  const auto r = track_fronts(c, p);
  BOOST_TEST_REQUIRE(r.waves.size() == 2u);
  BOOST_TEST(r.waves[0].speed_leading == C, tt::tolerance(1e-12));
  BOOST_TEST(r.waves[0].stage == Stage::austenite_elastic);
  BOOST_TEST(*r.waves[0].died_t == 1.0 / C, tt::tolerance(1e-12));
  BOOST_TEST(r.first_reflection.present);
  BOOST_TEST(r.first_reflection.t == 1.0 / C, tt::tolerance(1e-12));
  BOOST_TEST(c.sigma_at(r.first_reflection.wall.eps) == 300e6, tt::tolerance(1e-12));
  BOOST_TEST(r.first_reflection.wall.v == 0.0);
  BOOST_TEST_REQUIRE(r.snapshots.size() == 2u);
  BOOST_TEST(c.sigma_at(r.snapshots[0].at(0.25).eps) == 0.0);
  BOOST_TEST(c.sigma_at(r.snapshots[0].at(0.75).eps) == 150e6, tt::tolerance(1e-12));
  BOOST_TEST(c.sigma_at(r.snapshots[1].at(0.25).eps) == 300e6, tt::tolerance(1e-12));
  BOOST_TEST(c.sigma_at(r.snapshots[1].at(0.75).eps) == 150e6, tt::tolerance(1e-12));
  BOOST_TEST(arrival_time(r, c, 0.5, 100e6) == 0.5 / C, tt::tolerance(1e-12));
  BOOST_TEST(arrival_time(r, c, 0.25, 200e6) == 1.25 / C, tt::tolerance(1e-12));
  BOOST_TEST(arrival_time(r, c, 0.5, 400e6) == HUGE_VAL);
  // One signature: the tracking with the acoustic solver gives the same elastic solution.
  const auto a = track_fronts(c, p, riemann_acoustic);
  BOOST_TEST(a.events == r.events);
  BOOST_TEST(c.sigma_at(a.snapshots[1].at(0.25).eps) == 300e6, tt::tolerance(1e-12));
  BOOST_TEST(a.first_reflection.t == r.first_reflection.t, tt::tolerance(1e-12));
}

BOOST_AUTO_TEST_CASE(softening_rod_two_waves_stiffening_rod_one_shock) {
  const Curve soft = bilinear_curve(50e9, 0.01, 5e9, 0.2);
  const auto r = track_fronts(soft, step_problem({0.0}, {600e6}, 0.2e-3));
  BOOST_TEST_REQUIRE(r.waves.size() == 2u);
  BOOST_TEST(r.waves[0].speed_leading == std::sqrt(50e9 / rho), tt::tolerance(1e-12));
  BOOST_TEST(r.waves[1].speed_leading == std::sqrt(5e9 / rho), tt::tolerance(1e-12));
  BOOST_TEST(arrival_time(r, soft, 0.8, 550e6) == 0.2 / std::sqrt(5e9 / rho), tt::tolerance(1e-12));
  const Curve stiff = bilinear_curve(5e9, 0.01, 50e9, 0.2);
  const auto s = track_fronts(stiff, step_problem({0.0}, {300e6}, 0.2e-3));
  BOOST_TEST_REQUIRE(s.waves.size() == 1u);
  const double e = 0.01 + 250e6 / 50e9;
  BOOST_TEST(s.waves[0].speed_leading == std::sqrt(300e6 / (rho * e)), tt::tolerance(1e-12));
  BOOST_TEST(!s.waves[0].follows_curve);
}

BOOST_AUTO_TEST_CASE(eq74_reflection_reenters_the_transformation_branch) {
  // Trilinear curve; the incident wave carries sigma_I <= sigma_s, the reflected one
  // transforms: increment = (sigma_s - sigma_I) + (C2/C1)(2 sigma_I - sigma_s) by hand, which
  // tends to eq. (74)'s (C2/C1) sigma_I as sigma_I -> sigma_s.
  const double EA = 50e9, ET = 3e9, ss = 380e6;
  const Curve c = trilinear_curve(EA, ss, ET, 552e6, 10e9, 0.3);
  const double C1 = std::sqrt(EA / rho), C2 = std::sqrt(ET / rho);
  double prev_gap = 1e30;
  for (double sI : {300e6, 350e6, 370e6, 379e6, 380e6}) {
    const auto r = track_fronts(c, step_problem({0.0}, {sI}, 1.01 / C1));
    BOOST_TEST_REQUIRE(r.first_reflection.present);
    const double inc = c.sigma_at(r.first_reflection.wall.eps) - sI;
    BOOST_TEST(inc == (ss - sI) + C2 / C1 * (2 * sI - ss), tt::tolerance(1e-9));
    const double gap = std::abs(inc - C2 / C1 * sI);
    BOOST_TEST(gap <= prev_gap);
    prev_gap = gap;
  }
  BOOST_TEST(prev_gap <= 1e-6 * ss);  // exactly eq. (74) at sigma_I = sigma_s
  // Elastic case: eq. (72b), the increment is sigma_I.
  const auto e = track_fronts(c, step_problem({0.0}, {150e6}, 1.01 / C1));
  BOOST_TEST(c.sigma_at(e.first_reflection.wall.eps) - 150e6 == 150e6, tt::tolerance(1e-12));
}

BOOST_AUTO_TEST_CASE(loading_step_and_overtaking) {
  // 500 MPa, then 990 MPa at 0.075 ms on the NiTi backbone: the new wave (a composite shock
  // bridging the rest of the transformation and the martensite line) overtakes the
  // transformation fan; its first meeting with the fan's trailing front is at
  // t = t_s s_c / (s_c - s_t) from the speeds alone.
  const Curve poly = make_polygon(niti_backbone(), 200);
  const auto r = track_fronts(poly, step_problem({0.0, 0.075e-3}, {500e6, 990e6}, 0.3e-3));
  int tr = -1, comp = -1;
  for (std::size_t w = 0; w < r.waves.size(); ++w) {
    if (r.waves[w].stage == Stage::transformation && tr < 0) tr = static_cast<int>(w);
    if (r.waves[w].stage == Stage::mixed && comp < 0) comp = static_cast<int>(w);
  }
  BOOST_TEST_REQUIRE(tr >= 0);
  BOOST_TEST_REQUIRE(comp >= 0);
  const auto& T = r.waves[static_cast<std::size_t>(tr)];
  const auto& K = r.waves[static_cast<std::size_t>(comp)];
  BOOST_TEST(K.born_t == 0.075e-3, tt::tolerance(1e-12));
  BOOST_TEST(K.born_x == 1.0);
  BOOST_TEST(poly.sigma_at(K.ahead.eps) == 500e6, tt::tolerance(1e-9));
  BOOST_TEST(K.speed_leading > T.speed_trailing);
  const double t_meet = 0.075e-3 * K.speed_leading / (K.speed_leading - T.speed_trailing);
  double first = 1e30;
  for (const auto& f : r.fronts)
    if (f.wave == tr) first = std::min(first, f.t1);
  BOOST_TEST(first == t_meet, tt::tolerance(1e-9));
  BOOST_TEST(r.collisions > 0);
}

BOOST_AUTO_TEST_CASE(unloading_validity) {
  const Curve poly = make_polygon(niti_backbone(), 100);
  // Unloading inside the austenite elastic stage is exact (no violation).
  const auto ok = track_fronts(poly, step_problem({0.0, 0.05e-3}, {200e6, 100e6}, 0.2e-3));
  BOOST_TEST(ok.violations.empty());
  // Unloading from the transformation branch leaves the reference's validity.
  auto p = step_problem({0.0, 0.05e-3}, {500e6, 400e6}, 0.2e-3);
  const auto bad = track_fronts(poly, p);
  BOOST_TEST_REQUIRE(!bad.violations.empty());
  BOOST_TEST(bad.violations.front().t == 0.05e-3, tt::tolerance(1e-12));
  BOOST_TEST(bad.violations.front().x == 1.0);
  p.stop_on_violation = true;
  BOOST_REQUIRE_THROW(track_fronts(poly, p), InputError);
}

BOOST_AUTO_TEST_CASE(arrival_times_converge_at_first_order) {
  // 500 MPa on the NiTi backbone: arrival times at x = 0.5 m of stress levels inside the
  // transformation fan (399 levels, mean absolute error), polygon with N segments against
  // N = 3200. A level inside a fan arrives with the chord speed of the polygon edge that carries
  // it: error O(1/N).
  const Curve dense = niti_backbone();
  const auto p = step_problem({0.0}, {500e6}, 0.3e-3);
  auto times = [&](int n) {
    const Curve poly = make_polygon(dense, n);
    const auto r = track_fronts(poly, p);
    std::vector<double> t;
    for (int k = 1; k < 400; ++k) t.push_back(arrival_time(r, poly, 0.5, 380e6 + 120e6 * k / 400.0));
    return t;
  };
  const auto ref = times(3200);
  std::vector<double> err;
  for (int n : {50, 100, 200, 400}) {
    const auto t = times(n);
    double e = 0.0;
    for (std::size_t k = 0; k < t.size(); ++k) e += std::abs(t[k] - ref[k]);
    err.push_back(e / static_cast<double>(t.size()));
  }
  for (std::size_t k = 1; k < err.size(); ++k) {
    const double order = std::log2(err[k - 1] / err[k]);
    BOOST_TEST_MESSAGE("arrival-time error " << err[k - 1] << " -> " << err[k] << " s, order " << order);
    BOOST_TEST(order > 0.7);
    BOOST_TEST(order < 1.5);
  }
  BOOST_TEST(err.back() < 1e-3 * ref.back());
}

BOOST_AUTO_TEST_CASE(reusing_dead_front_slots_changes_nothing) {
  const Curve poly = make_polygon(niti_backbone(), 100);
  auto p = step_problem({0.0, 0.075e-3}, {500e6, 990e6}, 0.3e-3);
  p.sample_times = {0.1e-3, 0.2e-3, 0.3e-3};
  const auto full = track_fronts(poly, p);
  p.keep_history = false;
  const auto lean = track_fronts(poly, p);
  BOOST_TEST(lean.events == full.events);
  BOOST_TEST(lean.fronts_born == full.fronts_born);
  BOOST_TEST(lean.fronts.size() < full.fronts.size());
  BOOST_TEST_REQUIRE(lean.waves.size() == full.waves.size());
  for (std::size_t w = 0; w < lean.waves.size(); ++w)
    BOOST_TEST(lean.waves[w].died_t.value_or(-1.0) == full.waves[w].died_t.value_or(-1.0));
  BOOST_TEST_REQUIRE(lean.snapshots.size() == 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    BOOST_TEST(lean.snapshots[k].x == full.snapshots[k].x, tt::per_element());
    for (std::size_t i = 0; i < lean.snapshots[k].states.size(); ++i)
      BOOST_TEST(lean.snapshots[k].states[i].eps == full.snapshots[k].states[i].eps);
  }
}
