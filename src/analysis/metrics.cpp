// The studies' error metrics (include/smawave/analysis/metrics.hpp).
#include "smawave/analysis/metrics.hpp"

#include <algorithm>
#include <utility>

namespace smawave::analysis {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}

double path_error(const std::vector<double>& stress, double dt, const std::vector<double>& ref, double ref_dt) {
  if (ref.empty()) return kNaN;
  double peak = 0.0;
  for (double v : ref) peak = std::max(peak, std::abs(v));
  if (peak <= 0.0) return kNaN;
  const double tmax = ref_dt * static_cast<double>(ref.size());
  double err = 0.0;
  for (std::size_t i = 0; i < stress.size(); ++i) {
    const double t = dt * static_cast<double>(i + 1);
    if (t > tmax * (1.0 + 1e-9)) break;
    const double u = t / ref_dt - 1.0;  // index in ref
    double sref;
    if (u <= 0.0) {
      sref = ref[0] * (t / ref_dt);
    } else {
      const std::size_t j = std::min(static_cast<std::size_t>(std::floor(u + 1e-9)), ref.size() - 1);
      const double w = std::clamp(u - static_cast<double>(j), 0.0, 1.0);
      sref = j + 1 < ref.size() && w > 1e-9 ? (1.0 - w) * ref[j] + w * ref[j + 1] : ref[j];
    }
    err = std::max(err, std::abs(stress[i] - sref));
  }
  return err / peak;
}

double first_crossing(const std::vector<double>& t, const std::vector<double>& s, double level) {
  const double sg = level < 0.0 ? -1.0 : 1.0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (sg * s[i] >= sg * level) {
      if (i == 0) return t[0];
      const double a = sg * s[i - 1], b = sg * s[i], L = sg * level;
      const double w = b > a ? (L - a) / (b - a) : 1.0;
      return t[i - 1] + w * (t[i] - t[i - 1]);
    }
  }
  return kNaN;
}

double half_plateau(const std::vector<double>& s) {
  double peak = 0.0;
  for (double v : s) peak = std::max(peak, std::abs(v));
  if (peak <= 0.0) return 0.0;
  std::size_t i0 = 0;
  while (i0 < s.size() && std::abs(s[i0]) <= 0.05 * peak) ++i0;
  if (i0 == s.size()) return 0.0;
  const std::size_t w = std::max<std::size_t>(3, s.size() / 50);
  for (std::size_t i = i0; i + w < s.size(); ++i) {
    double lo = s[i], hi = s[i];
    for (std::size_t k = i; k <= i + w; ++k) {
      lo = std::min(lo, s[k]);
      hi = std::max(hi, s[k]);
    }
    if (hi - lo < 0.02 * peak) return 0.5 * s[i];
  }
  return 0.5 * std::copysign(peak, s[i0]);
}

namespace {

// Largest relative arrival-time error over the reference's gauges (NaN: none measured).
double arrival_error(const RodResult& run, const RodResult& ref, const Scene& s) {
  const double T = s.output.end_time;
  double out = kNaN;
  for (const auto& gr : ref.gauges) {
    const GaugeSeries* g = nullptr;
    for (const auto& c : run.gauges)
      if (std::abs(c.x - gr.x) < 1e-9 * std::max(1.0, s.rod.length)) g = &c;
    if (!g || gr.t.empty()) continue;
    const double level = half_plateau(gr.stress);
    if (level == 0.0) continue;
    const double tref = first_crossing(gr.t, gr.stress, level);
    if (std::isnan(tref)) continue;
    const double t = first_crossing(g->t, g->stress, level);
    const double err = std::isnan(t) ? 1.0 : std::abs(t - tref) / std::max(tref, 0.02 * T);
    out = std::isnan(out) ? err : std::max(out, err);
  }
  return out;
}

// L1 difference of the final profiles over the reference's points (NaN: not measurable).
double profile_error(const RodResult& run, const RodResult& ref, const Scene& s) {
  if (ref.profiles.empty() || run.profiles.empty()) return kNaN;
  const Profile& pr = ref.profiles.back();
  const Profile& pu = run.profiles.back();
  std::vector<std::pair<double, double>> a, b;
  for (std::size_t i = 0; i < pr.x.size(); ++i) a.emplace_back(pr.x[i], pr.stress[i]);
  for (std::size_t i = 0; i < pu.x.size(); ++i) b.emplace_back(pu.x[i], pu.stress[i]);
  std::sort(a.begin(), a.end());
  std::sort(b.begin(), b.end());
  double peak = 0.0;
  for (const auto& [x, v] : a) peak = std::max(peak, std::abs(v));
  if (a.size() < 2 || b.size() < 2 || !(peak > 0.0)) return kNaN;
  auto at = [&](double x) {
    if (x <= b.front().first) return b.front().second;
    if (x >= b.back().first) return b.back().second;
    auto it = std::lower_bound(b.begin(), b.end(), std::make_pair(x, -std::numeric_limits<double>::infinity()));
    const auto& [x1, v1] = *it;
    const auto& [x0, v0] = *(it - 1);
    return x1 > x0 ? v0 + (v1 - v0) * (x - x0) / (x1 - x0) : v1;
  };
  double integral = 0.0;
  for (std::size_t i = 1; i < a.size(); ++i) {
    const double d0 = std::abs(at(a[i - 1].first) - a[i - 1].second);
    const double d1 = std::abs(at(a[i].first) - a[i].second);
    integral += 0.5 * (d0 + d1) * (a[i].first - a[i - 1].first);
  }
  return integral / (s.rod.length * peak);
}

}  // namespace

RodError rod_error(const RodResult& run, const RodResult& ref, const Scene& s) {
  RodError e;
  e.arrival = arrival_error(run, ref, s);
  e.profile = profile_error(run, ref, s);
  return e;
}

}  // namespace smawave::analysis
