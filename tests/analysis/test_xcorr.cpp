#define BOOST_TEST_MODULE analysis_xcorr
// FFT cross-correlation: an exactly known shift is recovered to a small fraction of a sample
// spacing; clamping to a wave's band isolates one wave of a two-front gauge signal; the gauge
// pair is chosen from the wave's path and life.
#include <boost/test/data/test_case.hpp>
#include <boost/test/unit_test.hpp>

#include <cmath>

#include "smawave/analysis/xcorr.hpp"

using namespace smawave;
namespace bdata = boost::unit_test::data;

namespace {

// A Gaussian pulse of width `sigma` centred at c, sampled at k dt.
std::vector<double> pulse(std::size_t n, double dt, double c, double sigma) {
  std::vector<double> y(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) * dt - c;
    y[k] = std::exp(-t * t / (2 * sigma * sigma));
  }
  return y;
}

// A smoothed step from 0 to `height` at t = c, width w.
double step(double t, double c, double w, double height) { return 0.5 * height * (1 + std::tanh((t - c) / w)); }

// A gauge at x that sees fronts (speed, arrival at x = x0 at t = 0 ... ) with given jumps.
struct Front {
  double x_born, speed, level_from, level_to, width_s;
};
GaugeSeries gauge(double x, const std::vector<Front>& fronts, double dt, double t_end) {
  GaugeSeries g;
  g.x = x;
  for (double t = 0; t <= t_end; t += dt) {
    double s = 0;
    for (const auto& f : fronts) s += step(t, (f.x_born - x) / f.speed, f.width_s, f.level_to - f.level_from);
    g.t.push_back(t);
    g.stress.push_back(s);
    g.velocity.push_back(0.0);
  }
  return g;
}

}  // namespace

// Shifts in samples, including negative, integer and half-integer ones.
BOOST_DATA_TEST_CASE(exact_shift_recovered, bdata::make({0.0, 0.3, 17.37, 40.5, -5.61, 123.0}), shift_samples) {
  const double dt = 1e-7;
  const std::size_t n = 400;
  for (int upsample : {1, 4}) {
    XcorrOptions opt;
    opt.upsample = upsample;
    const auto a = pulse(n, dt, 150 * dt, 5 * dt);
    const auto b = pulse(n, dt, (150 + shift_samples) * dt, 5 * dt);
    const auto r = xcorr_shift(a, b, dt, opt);
    BOOST_REQUIRE(r.ok);
    BOOST_TEST(std::abs(r.shift / dt - shift_samples) < 0.005,
               "upsample " << upsample << ": shift " << r.shift / dt << " samples, exact " << shift_samples);
    BOOST_TEST(r.correlation > 0.999);
  }
}

BOOST_AUTO_TEST_CASE(narrow_pulse_needs_the_spectral_interpolation) {
  // A pulse only 1.5 samples wide: the plain parabola is off by more than 0.5% of a sample,
  // the spectrally interpolated correlation is not.
  const double dt = 1.0;
  const double shift = 20.3;
  const auto a = pulse(256, dt, 80, 1.5);
  const auto b = pulse(256, dt, 80 + shift, 1.5);
  XcorrOptions fine;
  fine.upsample = 8;
  BOOST_TEST(std::abs(xcorr_shift(a, b, dt, fine).shift - shift) < 0.005);
  XcorrOptions plain;
  plain.upsample = 1;
  BOOST_TEST(std::abs(xcorr_shift(a, b, dt, plain).shift - shift) > 0.005);
}

BOOST_AUTO_TEST_CASE(lag_range_and_degenerate_input) {
  const double dt = 1.0;
  // Two pulses in b: at +30 (bigger) and -20 (smaller) against a; restricting to negative lags
  // finds the smaller.
  auto a = pulse(300, dt, 150, 4);
  auto b = pulse(300, dt, 180, 4);
  const auto b2 = pulse(300, dt, 130, 4);
  for (std::size_t k = 0; k < b.size(); ++k) b[k] += 0.5 * b2[k];
  BOOST_TEST(std::abs(xcorr_shift(a, b, dt).shift - 30) < 0.05);
  XcorrOptions neg;
  neg.max_lag = 0;
  BOOST_TEST(std::abs(xcorr_shift(a, b, dt, neg).shift + 20) < 0.05);
  // A zero signal has no correlation peak.
  BOOST_TEST(!xcorr_shift(std::vector<double>(50, 0.0), b, dt).ok);
  BOOST_TEST(!xcorr_shift({1.0, 2.0}, {1.0, 2.0}, dt).ok);
}

BOOST_AUTO_TEST_CASE(helpers) {
  const auto r = resample_uniform({0, 1, 3}, {0, 2, 6}, -1, 0.5, 10);
  BOOST_TEST(r[0] == 0.0);       // held before the start
  BOOST_TEST(r[3] == 1.0);       // t = 0.5
  BOOST_TEST(r[6] == 4.0);       // t = 2
  BOOST_TEST(r[9] == 6.0);       // t = 3.5, held after the end
  const auto c = clamp_band({-5, 0, 5, 10}, 8, 1);
  BOOST_TEST(c == (std::vector<double>{1, 1, 5, 8}), boost::test_tools::per_element());
  const auto d = differentiate({0, 1, 4, 9}, 0.5);
  BOOST_TEST(d == (std::vector<double>{2, 4, 8, 10}), boost::test_tools::per_element());
}

BOOST_AUTO_TEST_CASE(one_smoothed_front_between_two_gauges) {
  // A front from 0 to -300 MPa (compression) running toward x = 0 at 2879 m/s.
  const double c = 2879.0, dt = 2e-7;
  const Front f{1.0, c, 0.0, -300e6, 1.5e-6};
  const auto g1 = gauge(0.8, {f}, dt, 0.4e-3), g2 = gauge(0.3, {f}, dt, 0.4e-3);
  const auto s = gauge_wave_speed(g1, g2, 0.0, -300e6);
  BOOST_REQUIRE_MESSAGE(s.ok, s.why);
  BOOST_TEST(std::abs(s.speed / c - 1) < 1e-3, "speed " << s.speed);
  BOOST_TEST(s.distance == 0.5, boost::test_tools::tolerance(1e-12));
}

BOOST_AUTO_TEST_CASE(two_front_signal_each_wave_isolated_by_its_band) {
  // An elastic precursor 0 -> 380 MPa at 2879 m/s and a transformation front 380 -> 500 MPa at
  // 640 m/s, both born at the loaded end at t = 0: each gauge sees two steps.
  const double dt = 2e-7, t_end = 0.8e-3;
  const Front el{1.0, 2879.0, 0.0, 380e6, 1.0e-6};
  const Front tr{1.0, 640.0, 380e6, 500e6, 3.0e-6};
  const auto g1 = gauge(0.9, {el, tr}, dt, t_end), g2 = gauge(0.6, {el, tr}, dt, t_end);
  const auto se = gauge_wave_speed(g1, g2, 0.0, 380e6);
  const auto st = gauge_wave_speed(g1, g2, 380e6, 500e6);
  BOOST_REQUIRE_MESSAGE(se.ok, se.why);
  BOOST_REQUIRE_MESSAGE(st.ok, st.why);
  BOOST_TEST(std::abs(se.speed / 2879.0 - 1) < 2e-3, "elastic " << se.speed);
  BOOST_TEST(std::abs(st.speed / 640.0 - 1) < 2e-3, "transformation " << st.speed);
  // Without the band (the whole jump 0 -> 500 MPa) the sharper, larger precursor dominates the
  // correlation and the transformation wave is not seen at all.
  const auto mixed = gauge_wave_speed(g1, g2, 0.0, 500e6, 0.0);
  BOOST_TEST(mixed.ok);
  BOOST_TEST(std::abs(mixed.speed / 640.0 - 1) > 0.5);
}

BOOST_AUTO_TEST_CASE(gauge_pair_from_the_wave_path) {
  const double dt = 2e-7, t_end = 0.5e-3, L = 1.0;
  const Front el{1.0, 2879.0, 0.0, 380e6, 1.0e-6};
  const Front tr{1.0, 640.0, 380e6, 500e6, 3.0e-6};
  std::vector<GaugeSeries> gs;
  for (double x : {0.0, 0.25, 0.5, 0.7, 0.9}) gs.push_back(gauge(x, {el, tr}, dt, t_end));
  Wave w;
  w.kind = "transformation";
  w.speed = 650;  // the fronts' estimate: only used to choose gauges
  w.stress_ahead = 380e6;
  w.stress_behind = 500e6;
  w.born_x = 1.0;
  // Alive to the end: reaches x = 0.7 at 0.46 ms, not 0.5 (0.77 ms): gauges 0.9 and 0.7.
  auto s = wave_speed_from_gauges(gs, w, L, t_end);
  BOOST_REQUIRE_MESSAGE(s.ok, s.why);
  BOOST_TEST(s.x_first == 0.9);
  BOOST_TEST(s.x_second == 0.7);
  BOOST_TEST(std::abs(s.speed / 640.0 - 1) < 2e-3);
  // Overtaken at 0.3 ms: only one gauge (0.9, at 0.15 ms) is passed in its life.
  w.died_t = 0.3e-3;
  s = wave_speed_from_gauges(gs, w, L, t_end);
  BOOST_TEST(!s.ok);
  BOOST_TEST(!s.why.empty());
  // The elastic precursor reaches every gauge but the one at the wall (excluded).
  Wave e = w;
  e.kind = "austenite_elastic";
  e.speed = 2900;
  e.stress_ahead = 0;
  e.stress_behind = 380e6;
  e.died_t.reset();
  s = wave_speed_from_gauges(gs, e, L, t_end);
  BOOST_REQUIRE(s.ok);
  BOOST_TEST(s.x_first == 0.9);
  BOOST_TEST(s.x_second == 0.25);
  BOOST_TEST(std::abs(s.speed / 2879.0 - 1) < 2e-3);
}

BOOST_AUTO_TEST_CASE(band_from_the_gauges_excludes_a_slower_wave_ahead) {
  // A slow wave (380 -> 700 MPa, 500 m/s) passes both gauges before a fast one (700 -> 889 MPa,
  // 1000 m/s, born 0.15 ms later) that will overtake it further on. The fast wave's table levels
  // are those of its mature track, after the overtaking (380 -> 889 MPa): a band built from
  // them takes in the slow wave's jump at these gauges. The band read off the gauges around the
  // predicted arrivals does not.
  const double dt = 2e-7, t_end = 0.4e-3, L = 1.0;
  const Front el{1.0, 2879.0, 0.0, 380e6, 1.0e-6};
  const Front slow{1.0, 500.0, 380e6, 700e6, 4.0e-6};
  const Front fast{1.0 + 1000.0 * 0.15e-3, 1000.0, 700e6, 889e6, 4.0e-6};
  std::vector<GaugeSeries> gs;
  for (double x : {0.95, 0.9}) gs.push_back(gauge(x, {el, slow, fast}, dt, t_end));
  Wave w;
  w.kind = "composite";
  w.speed = 1000.0;
  w.stress_ahead = 380e6;
  w.stress_behind = 889e6;
  w.born_x = 1.0;
  w.born_t = 0.15e-3;
  const auto s = wave_speed_from_gauges(gs, w, L, t_end);
  BOOST_REQUIRE_MESSAGE(s.ok, s.why);
  BOOST_TEST(std::abs(s.speed / 1000.0 - 1) < 2e-3, "speed " << s.speed);
}
