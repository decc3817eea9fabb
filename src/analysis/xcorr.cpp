#include "smawave/analysis/xcorr.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <mutex>

#include <fftw3.h>

#include "smawave/core/error.hpp"
#include "median.hpp"

namespace smawave {
namespace {

// FFTW's planner is not thread-safe (fftw_execute is): the validation suite measures scenes in
// parallel threads, so planning and destroying plans are serialised. The mutex holds no state.
std::mutex& planner_mutex() {
  static std::mutex m;
  return m;
}

// RAII owners of FFTW memory and plans.
struct FftwReal {
  double* p = nullptr;
  explicit FftwReal(std::size_t n) : p(static_cast<double*>(fftw_malloc(sizeof(double) * n))) {
    if (!p) throw InternalError("fftw_malloc failed");
    std::fill(p, p + n, 0.0);
  }
  ~FftwReal() { fftw_free(p); }
  FftwReal(const FftwReal&) = delete;
  FftwReal& operator=(const FftwReal&) = delete;
};
struct FftwComplex {
  fftw_complex* p = nullptr;
  explicit FftwComplex(std::size_t n) : p(static_cast<fftw_complex*>(fftw_malloc(sizeof(fftw_complex) * n))) {
    if (!p) throw InternalError("fftw_malloc failed");
    for (std::size_t i = 0; i < n; ++i) p[i][0] = p[i][1] = 0.0;
  }
  ~FftwComplex() { fftw_free(p); }
  FftwComplex(const FftwComplex&) = delete;
  FftwComplex& operator=(const FftwComplex&) = delete;
};
struct Plan {
  fftw_plan p = nullptr;
  explicit Plan(fftw_plan q) : p(q) {
    if (!p) throw InternalError("FFTW could not make a plan");
  }
  ~Plan() {
    std::lock_guard<std::mutex> lock(planner_mutex());
    fftw_destroy_plan(p);
  }
  Plan(const Plan&) = delete;
  Plan& operator=(const Plan&) = delete;
};

std::size_t next_pow2(std::size_t n) {
  std::size_t p = 1;
  while (p < n) p <<= 1;
  return p;
}

// Forward real transform of y zero-padded to n.
void forward(const std::vector<double>& y, std::size_t n, FftwComplex& out) {
  FftwReal in(n);
  std::copy(y.begin(), y.end(), in.p);
  fftw_plan raw;
  {
    std::lock_guard<std::mutex> lock(planner_mutex());
    raw = fftw_plan_dft_r2c_1d(static_cast<int>(n), in.p, out.p, FFTW_ESTIMATE);
  }
  Plan plan(raw);
  fftw_execute(plan.p);
}

}  // namespace

XcorrResult xcorr_shift(const std::vector<double>& a, const std::vector<double>& b, double dt,
                        const XcorrOptions& opt) {
  XcorrResult res;
  const std::size_t n = std::min(a.size(), b.size());
  if (n < 3 || !(dt > 0)) return res;
  double ea = 0, eb = 0;
  for (std::size_t i = 0; i < n; ++i) {
    ea += a[i] * a[i];
    eb += b[i] * b[i];
  }
  if (!(ea > 0) || !(eb > 0)) return res;
  // Linear correlation: pad to at least 2n - 1.
  const std::size_t N = next_pow2(2 * n);
  const std::size_t U = static_cast<std::size_t>(std::max(1, opt.upsample));
  const std::size_t M = N * U;
  FftwComplex A(N / 2 + 1), B(N / 2 + 1);
  forward(std::vector<double>(a.begin(), a.begin() + static_cast<long>(n)), N, A);
  forward(std::vector<double>(b.begin(), b.begin() + static_cast<long>(n)), N, B);
  // Cross spectrum conj(A) B, zero-padded to M / 2 + 1 bins; the Nyquist bin of N is split
  // between +N/2 and -N/2 (only the +N/2 half is stored in the half-complex layout).
  FftwComplex R(M / 2 + 1);
  for (std::size_t k = 0; k <= N / 2; ++k) {
    const std::complex<double> ca(A.p[k][0], -A.p[k][1]), cb(B.p[k][0], B.p[k][1]);
    std::complex<double> v = ca * cb;
    if (U > 1 && k == N / 2) v *= 0.5;
    R.p[k][0] = v.real();
    R.p[k][1] = v.imag();
  }
  FftwReal r(M);
  fftw_plan raw;
  {
    std::lock_guard<std::mutex> lock(planner_mutex());
    raw = fftw_plan_dft_c2r_1d(static_cast<int>(M), R.p, r.p, FFTW_ESTIMATE);
  }
  {
    Plan plan(raw);
    fftw_execute(plan.p);
  }
  // r[j] = N * correlation at lag j / U samples (negative lags wrap to the end).
  const double fine = dt / static_cast<double>(U);
  auto lag_of = [&](std::size_t j) {
    const long jj = j <= M / 2 ? static_cast<long>(j) : static_cast<long>(j) - static_cast<long>(M);
    return static_cast<double>(jj) * fine;
  };
  const double max_abs_lag = static_cast<double>(n - 1) * dt;
  std::size_t best = M;
  double best_v = -std::numeric_limits<double>::infinity();
  for (std::size_t j = 0; j < M; ++j) {
    const double lag = lag_of(j);
    if (std::abs(lag) > max_abs_lag || lag < opt.min_lag || lag > opt.max_lag) continue;
    if (r.p[j] > best_v) {
      best_v = r.p[j];
      best = j;
    }
  }
  if (best == M || !(best_v > 0)) return res;
  const double y0 = r.p[(best + M - 1) % M], y1 = r.p[best], y2 = r.p[(best + 1) % M];
  const double den = y0 - 2 * y1 + y2;
  double delta = den < 0 ? 0.5 * (y0 - y2) / den : 0.0;
  delta = std::clamp(delta, -0.5, 0.5);
  res.shift = lag_of(best) + delta * fine;
  const double peak = y1 - 0.25 * (y0 - y2) * delta;
  res.correlation = peak / static_cast<double>(N) / std::sqrt(ea * eb);
  res.ok = std::isfinite(res.shift);
  return res;
}

std::vector<double> resample_uniform(const std::vector<double>& t, const std::vector<double>& y, double t0,
                                     double dt, std::size_t n) {
  std::vector<double> out(n, 0.0);
  const std::size_t m = std::min(t.size(), y.size());
  if (m == 0) return out;
  std::size_t j = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double tk = t0 + static_cast<double>(k) * dt;
    if (tk <= t[0]) { out[k] = y[0]; continue; }
    if (tk >= t[m - 1]) { out[k] = y[m - 1]; continue; }
    while (j + 1 < m && t[j + 1] < tk) ++j;
    const double span = t[j + 1] - t[j];
    const double w = span > 0 ? (tk - t[j]) / span : 0.0;
    out[k] = (1 - w) * y[j] + w * y[j + 1];
  }
  return out;
}

std::vector<double> clamp_band(const std::vector<double>& y, double lo, double hi) {
  const double a = std::min(lo, hi), b = std::max(lo, hi);
  std::vector<double> out(y.size());
  std::transform(y.begin(), y.end(), out.begin(), [&](double v) { return std::clamp(v, a, b); });
  return out;
}

std::vector<double> differentiate(const std::vector<double>& y, double dt) {
  const std::size_t n = y.size();
  std::vector<double> d(n, 0.0);
  if (n < 2 || !(dt > 0)) return d;
  d[0] = (y[1] - y[0]) / dt;
  d[n - 1] = (y[n - 1] - y[n - 2]) / dt;
  for (std::size_t i = 1; i + 1 < n; ++i) d[i] = (y[i + 1] - y[i - 1]) / (2 * dt);
  return d;
}

namespace {

double median_spacing(const std::vector<double>& t) {
  std::vector<double> d;
  for (std::size_t i = 1; i < t.size(); ++i)
    if (t[i] > t[i - 1]) d.push_back(t[i] - t[i - 1]);
  return d.empty() ? 0.0 : detail::median(std::move(d));
}

}  // namespace

GaugeSpeed gauge_wave_speed(const GaugeSeries& first, const GaugeSeries& second, double ahead, double behind,
                            double band_margin, double t_max, const XcorrOptions& opt) {
  GaugeSpeed g;
  g.x_first = first.x;
  g.x_second = second.x;
  g.distance = std::abs(second.x - first.x);
  if (first.t.size() < 3 || second.t.size() < 3) {
    g.why = "fewer than three gauge samples";
    return g;
  }
  if (!(g.distance > 0)) {
    g.why = "the two gauges are at the same place";
    return g;
  }
  const double jump = behind - ahead;
  if (jump == 0.0) {
    g.why = "the wave carries no stress jump";
    return g;
  }
  const double t0 = std::max(first.t.front(), second.t.front());
  const double t1 = std::min({first.t.back(), second.t.back(), t_max});
  const double dt = std::min(median_spacing(first.t), median_spacing(second.t));
  if (!(dt > 0) || !(t1 > t0)) {
    g.why = "the gauge signals share no time span";
    return g;
  }
  const std::size_t n = static_cast<std::size_t>(std::floor((t1 - t0) / dt)) + 1;
  const double lo = ahead + band_margin * jump, hi = behind - band_margin * jump;
  auto pulse = [&](const GaugeSeries& s) {
    return differentiate(clamp_band(resample_uniform(s.t, s.stress, t0, dt, n), lo, hi), dt);
  };
  XcorrOptions o = opt;
  o.min_lag = std::max(o.min_lag, 0.0);  // the second gauge sees the wave later
  const XcorrResult xr = xcorr_shift(pulse(first), pulse(second), dt, o);
  if (!xr.ok || !(xr.shift > 0)) {
    g.why = "no correlation peak at a positive lag (the wave does not cross the band at both gauges)";
    return g;
  }
  g.shift = xr.shift;
  g.correlation = xr.correlation;
  g.speed = g.distance / xr.shift;
  g.ok = true;
  return g;
}

GaugeSpeed wave_speed_from_gauges(const std::vector<GaugeSeries>& gauges, const Wave& wave, double length,
                                  double t_end, double band_margin, double edge_margin) {
  GaugeSpeed none;
  if (!(wave.speed > 0)) {
    none.why = "the wave has no speed";
    return none;
  }
  const bool reflected = wave.kind.rfind("reflected_", 0) == 0;
  const double dir = reflected ? 1.0 : -1.0;  // incident waves run toward the fixed end x = 0
  const double t_life = wave.died_t ? std::min(*wave.died_t, t_end) : t_end;
  // The front must have passed the gauge completely: a margin of 2% of the rod's transit time.
  const double margin = 0.02 * length / wave.speed;
  struct Hit {
    const GaugeSeries* g;
    double t;
  };
  std::vector<Hit> hits;
  for (const auto& g : gauges) {
    if (g.x < edge_margin * length || g.x > (1 - edge_margin) * length) continue;
    const double dist = (g.x - wave.born_x) * dir;
    if (dist <= 0) continue;
    const double tg = wave.born_t + dist / wave.speed;
    if (tg + margin > t_life) continue;
    hits.push_back({&g, tg});
  }
  if (hits.size() < 2) {
    none.why = "fewer than two gauges see this wave during its life";
    return none;
  }
  std::sort(hits.begin(), hits.end(), [](const Hit& a, const Hit& b) { return a.t < b.t; });
  // The band is what each gauge reads just before and just after the wave's predicted arrival
  // (medians over [t - 1.5m, t - 0.5m] and [t + 0.5m, t + 1.5m]), intersected over the two gauges: the
  // wave's own levels are those of its mature track, and where it has not yet overtaken a
  // slower wave they take in that wave's jump too (Fig. 10: the composite runs into the 500 MPa
  // transformation plateau at the near gauges, into 381 MPa late in its life).
  double ahead = wave.stress_ahead, behind = wave.stress_behind;
  {
    const double jump = behind - ahead, sgn = jump > 0 ? 1.0 : -1.0;
    auto level = [&](const GaugeSeries& g, double ta, double tb) {
      std::vector<double> v;
      for (std::size_t i = 0; i < g.t.size(); ++i)
        if (g.t[i] >= ta && g.t[i] <= tb) v.push_back(g.stress[i]);
      return v.empty() ? std::numeric_limits<double>::quiet_NaN() : detail::median(std::move(v));
    };
    double pre = -sgn * std::numeric_limits<double>::infinity(), post = sgn * std::numeric_limits<double>::infinity();
    bool ok = true;
    for (const Hit* h : {&hits.front(), &hits.back()}) {
      const double a = level(*h->g, h->t - 1.5 * margin, h->t - 0.5 * margin);
      const double b = level(*h->g, h->t + 0.5 * margin, std::min(h->t + 1.5 * margin, t_end));
      if (!std::isfinite(a) || !std::isfinite(b)) { ok = false; break; }
      pre = sgn > 0 ? std::max(pre, a) : std::min(pre, a);
      post = sgn > 0 ? std::min(post, b) : std::max(post, b);
    }
    // Keep the wave's own levels unless the gauges' band is a clear part of its jump.
    if (ok && (post - pre) * sgn >= 0.3 * std::abs(jump) && (pre - ahead) * sgn >= 0 && (behind - post) * sgn >= 0) {
      ahead = pre;
      behind = post;
    }
  }
  // Measure only up to the wave's death (plus the margin): after an overtaking another wave
  // may cross the same band at these gauges.
  return gauge_wave_speed(*hits.front().g, *hits.back().g, ahead, behind, band_margin, std::min(t_end, t_life + margin));
}

}  // namespace smawave
