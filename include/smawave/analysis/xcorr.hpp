#pragma once
// Wave speeds from gauge signals: the second, independent way of measuring a wave (the first is
// the front tracking of fronts.hpp).
//
// Two gauges at x_a and x_b see the same wave at times t_a and t_b; its speed is
// |x_a - x_b| / |t_b - t_a|. The time shift is the lag that maximises the cross-correlation
//     r(tau) = sum_t a(t) b(t + tau)
// computed with FFTW (r2c, multiply by the conjugate, c2r), zero-padded so that it is the linear
// (not circular) correlation, interpolated spectrally by `upsample` (the cross spectrum padded
// with zeros) and refined to a sub-sample peak by a parabola through the three highest samples.
//
// A gauge records every wave that passes it. To isolate one wave, both signals are clamped to
// the band between that wave's stress ahead and behind (shrunk by a margin, so that plateau
// noise is cut off), differentiated, and only then correlated: the clamped derivative is a pulse
// where the signal crosses the band, i.e. where this wave passes, and zero elsewhere, as long
// as no other wave crosses the same band at that gauge.
#include <string>
#include <vector>

#include "smawave/core/result.hpp"

namespace smawave {

struct XcorrOptions {
  int upsample = 4;          // spectral interpolation factor of the correlation (>= 1)
  double min_lag = -1e300;   // s, search range of the lag (default: every lag)
  double max_lag = 1e300;    // s
};

struct XcorrResult {
  bool ok = false;
  double shift = 0.0;        // s, b(t) ~ a(t - shift)
  double correlation = 0.0;  // peak / sqrt(sum a^2 sum b^2): 1 for identical shapes
};

// Time shift of b against a; both sampled on one uniform grid of spacing dt (same length).
XcorrResult xcorr_shift(const std::vector<double>& a, const std::vector<double>& b, double dt,
                        const XcorrOptions& opt = {});

// y(t) linearly interpolated at t0 + k dt, k = 0..n-1 (held constant beyond the ends).
std::vector<double> resample_uniform(const std::vector<double>& t, const std::vector<double>& y,
                                     double t0, double dt, std::size_t n);
// Each value clamped to [min(lo, hi), max(lo, hi)].
std::vector<double> clamp_band(const std::vector<double>& y, double lo, double hi);
// Central differences (one-sided at the ends).
std::vector<double> differentiate(const std::vector<double>& y, double dt);

struct GaugeSpeed {
  bool ok = false;
  std::string why;           // when not ok: why no speed was measured
  double speed = 0.0;        // m/s
  double shift = 0.0;        // s, arrival at the far gauge minus arrival at the near gauge
  double distance = 0.0;     // m, between the two gauges
  double correlation = 0.0;
  double x_first = 0.0, x_second = 0.0;  // m, gauge the wave passes first, then second
};

// Speed of the wave that takes the stress from `ahead` to `behind` (Pa), passing gauge `first`
// before gauge `second`. band_margin: fraction of |behind - ahead| cut off at each end of the
// band. t_max: ignore samples after this time (s; default: all).
GaugeSpeed gauge_wave_speed(const GaugeSeries& first, const GaugeSeries& second, double ahead,
                            double behind, double band_margin = 0.1, double t_max = 1e300,
                            const XcorrOptions& opt = {});

// Picks, for the wave, the two gauges farthest apart that it crosses during its life (more than
// edge_margin * length from either end of the rod and, if it is overtaken, before that), and
// measures its speed there. The band is what the two gauges read just before and just after the
// wave's predicted arrival (intersected), unless that is less than 30% of the wave's own jump or
// falls outside it; then the wave's levels. length: rod length (m); t_end: end of the signals (s).
GaugeSpeed wave_speed_from_gauges(const std::vector<GaugeSeries>& gauges, const Wave& wave,
                                  double length, double t_end, double band_margin = 0.1,
                                  double edge_margin = 0.02);

}  // namespace smawave
