#include "smawave/analysis/fronts.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include <gsl/gsl_fit.h>

#include "smawave/core/error.hpp"
#include "smawave/core/units.hpp"
#include "smawave/material/model.hpp"
#include "median.hpp"

namespace smawave {

LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y) {
  LineFit f;
  const std::size_t n = std::min(x.size(), y.size());
  if (n < 2) return f;
  double cov00 = 0, cov01 = 0, cov11 = 0, sumsq = 0;
  gsl_fit_linear(x.data(), 1, y.data(), 1, n, &f.c0, &f.c1, &cov00, &cov01, &cov11, &sumsq);
  // gsl's cov11 is scaled by the residual variance sumsq / (n - 2).
  f.c1_stderr = n > 2 ? std::sqrt(std::max(cov11, 0.0)) : 0.0;
  return f;
}

namespace {

struct Plateau {
  std::size_t i0, i1;  // inclusive index range
  double level;
};

// Greedy split of a profile into plateaus: a run is extended while max - min stays within tol.
std::vector<Plateau> plateaus(const std::vector<double>& x, const std::vector<double>& s, double tol,
                              double min_len) {
  std::vector<Plateau> out;
  const std::size_t n = s.size();
  std::size_t i = 0;
  while (i < n) {
    double lo = s[i], hi = s[i];
    std::size_t j = i;
    while (j + 1 < n) {
      const double nlo = std::min(lo, s[j + 1]), nhi = std::max(hi, s[j + 1]);
      if (nhi - nlo > tol) break;
      lo = nlo;
      hi = nhi;
      ++j;
    }
    if (x[j] - x[i] >= min_len) {
      double sum = 0;
      for (std::size_t k = i; k <= j; ++k) sum += s[k];
      out.push_back({i, j, sum / static_cast<double>(j - i + 1)});
      i = j + 1;
    } else {
      ++i;
    }
  }
  // Merge neighbours whose levels agree (a plateau split by noise).
  std::vector<Plateau> merged;
  for (const auto& p : out) {
    if (!merged.empty() && std::abs(merged.back().level - p.level) <= tol) {
      auto& m = merged.back();
      const double w0 = static_cast<double>(m.i1 - m.i0 + 1), w1 = static_cast<double>(p.i1 - p.i0 + 1);
      m.level = (m.level * w0 + p.level * w1) / (w0 + w1);
      m.i1 = p.i1;
    } else {
      merged.push_back(p);
    }
  }
  // A plateau's level is its median, not its mean: the greedy run takes in the foot of the
  // smeared fronts on either side (up to tol away from the level), and the mean of those feet
  // pulls each level toward its neighbour, shrinking every jump on a coarse or diffusive rod.
  for (auto& m : merged)
    m.level = detail::median({s.begin() + static_cast<std::ptrdiff_t>(m.i0), s.begin() + static_cast<std::ptrdiff_t>(m.i1) + 1});
  return merged;
}

// Moving average over +-frac L: MPM and unlimited schemes ring behind a front, and a plateau is
// a plateau of the mean stress, not of the ringing.
std::vector<double> smooth(const std::vector<double>& x, const std::vector<double>& raw, double frac) {
  const double L = x.back() - x.front();
  const double dx = L / static_cast<double>(x.size() - 1);
  const auto w = static_cast<std::ptrdiff_t>(std::floor(frac * L / dx));
  std::vector<double> s(raw.size());
  const auto n = static_cast<std::ptrdiff_t>(raw.size());
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    double sum = 0;
    for (std::ptrdiff_t k = i - w; k <= i + w; ++k) sum += raw[static_cast<std::size_t>(std::clamp<std::ptrdiff_t>(k, 0, n - 1))];
    s[static_cast<std::size_t>(i)] = sum / static_cast<double>(2 * w + 1);
  }
  return s;
}

// Snapshot it of the x-t field, smoothed over +-frac L.
std::vector<double> smoothed_row(const XTField& xt, std::size_t it, double frac) {
  const auto row = xt.stress.begin() + static_cast<std::ptrdiff_t>(it * xt.x.size());
  return smooth(xt.x, std::vector<double>(row, row + static_cast<std::ptrdiff_t>(xt.x.size())), frac);
}

// The crossing of `level` by the profile s(x) nearest x_pred (first of equals), with its distance;
// NaN and infinity when s never crosses it.
std::pair<double, double> nearest_crossing(const std::vector<double>& x, const std::vector<double>& s, double level,
                                           double x_pred) {
  double best = std::numeric_limits<double>::quiet_NaN(), best_d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i + 1 < x.size(); ++i) {
    const double a = s[i] - level, b = s[i + 1] - level;
    if ((a < 0) == (b < 0) && a != 0.0) continue;
    const double xc = a == b ? x[i] : x[i] + (x[i + 1] - x[i]) * a / (a - b);
    const double d = std::abs(xc - x_pred);
    if (d < best_d) { best_d = d; best = xc; }
  }
  return {best, best_d};
}

// find_fronts on a profile that is already smoothed.
std::vector<FrontSample> fronts_of_smoothed(const std::vector<double>& x, const std::vector<double>& s, double peak,
                                            const FrontOptions& opt) {
  std::vector<FrontSample> out;
  if (x.size() < 3 || peak <= 0) return out;
  const double L = x.back() - x.front();
  const auto pl = plateaus(x, s, opt.plateau_rel_tol * peak, opt.min_plateau_frac * L);
  for (std::size_t k = 0; k + 1 < pl.size(); ++k) {
    const Plateau& a = pl[k];
    const Plateau& b = pl[k + 1];
    if (std::abs(b.level - a.level) < opt.min_jump_rel * peak) continue;
    const double mid = 0.5 * (a.level + b.level);
    // Crossing of the mid level between the end of plateau a and the start of plateau b.
    double xc = 0.5 * (x[a.i1] + x[b.i0]);
    for (std::size_t i = a.i1; i < b.i0; ++i) {
      const double s0 = s[i] - mid, s1 = s[i + 1] - mid;
      if (s0 == 0.0) { xc = x[i]; break; }
      if ((s0 < 0) != (s1 < 0)) {
        xc = x[i] + (x[i + 1] - x[i]) * s0 / (s0 - s1);
        break;
      }
    }
    out.push_back({xc, a.level, b.level});
  }
  return out;
}

}  // namespace

std::vector<FrontSample> find_fronts(const std::vector<double>& x, const std::vector<double>& raw, double peak,
                                     const FrontOptions& opt) {
  if (x.size() < 3 || peak <= 0) return {};
  return fronts_of_smoothed(x, smooth(x, raw, opt.smooth_frac), peak, opt);
}

std::string stage_of_level(double stress, const Scene& scene) {
  Model1D model(scene.material, scene.physics);
  const Thresholds th = model.thresholds(scene.material.nominal_strain_rate);
  const double s = std::abs(stress);
  const double margin = 1.0 + 1e-3;
  if (!scene.physics.transformation && !scene.physics.plasticity) return "austenite_elastic";
  if (scene.physics.transformation && s <= th.sigma_s * margin) return "austenite_elastic";
  if (scene.physics.transformation && s <= th.sigma_f * margin &&
      (!scene.physics.plasticity || s <= th.sigma_y * margin))
    return "transformation";
  if (scene.physics.plasticity && s > th.sigma_y * margin) return "plastic";
  return scene.physics.transformation ? "martensite_elastic" : "austenite_elastic";
}

namespace {

struct Track {
  std::vector<double> t, x;
  std::vector<double> aheads, behinds;  // levels at each sample
  double ahead = 0, behind = 0;         // running means, for linking
  int dir = 0;  // -1 toward the fixed end, +1 toward the loaded end, 0 unknown
  std::size_t last = 0;  // snapshot index of the last sample
  bool open = true;
};

// Least squares, then again without the samples whose residual exceeds 3 times the median
// absolute residual (a front caught mid-formation at birth, or a ringing plateau split).
LineFit robust_fit(const std::vector<double>& t, const std::vector<double>& x) {
  LineFit f = fit_line(t, x);
  if (t.size() < 6) return f;
  std::vector<double> r(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) r[i] = std::abs(x[i] - (f.c0 + f.c1 * t[i]));
  const double med = detail::median(r);
  std::vector<double> tt, xx;
  for (std::size_t i = 0; i < t.size(); ++i)
    if (r[i] <= 3.0 * med + 1e-12) {
      tt.push_back(t[i]);
      xx.push_back(x[i]);
    }
  return tt.size() >= 4 && tt.size() < t.size() ? fit_line(tt, xx) : f;
}

}  // namespace

namespace {

// What the linking of fronts into tracks needs of the scene and the field.
struct LinkScale {
  double cmax, level_tol, length;
};

// The best open track for front f at snapshot time t (levels match and the position is reachable
// from the last sample), or -1.
int best_track(const std::vector<Track>& tracks, const std::vector<bool>& used, const FrontSample& f, double t,
               const LinkScale& sc) {
  int best = -1;
  double best_cost = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < tracks.size(); ++k) {
    const Track& tr = tracks[k];
    if (!tr.open || used[k]) continue;
    const double dt = t - tr.t.back();
    if (dt <= 0) continue;
    double pred = tr.x.back();
    if (tr.x.size() >= 2) {
      const double v = (tr.x.back() - tr.x.front()) / (tr.t.back() - tr.t.front());
      pred += v * dt;
    }
    const double dx = std::abs(f.x - pred);
    if (dx > sc.cmax * dt + 0.02 * sc.length) continue;
    const double dlev = std::abs(f.ahead - tr.ahead) + std::abs(f.behind - tr.behind);
    if (dlev > 2 * sc.level_tol) continue;
    const double cost = dx / (sc.cmax * dt + 1e-12) + dlev / sc.level_tol;
    if (cost < best_cost) { best_cost = cost; best = static_cast<int>(k); }
  }
  return best;
}

// The fronts of every (smoothed) snapshot linked into tracks.
std::vector<Track> link_tracks(const XTField& xt, const std::vector<std::vector<double>>& rows, double peak,
                               const LinkScale& sc, const FrontOptions& opt) {
  std::vector<Track> tracks;
  for (std::size_t it = 0; it < rows.size(); ++it) {
    const auto fronts = fronts_of_smoothed(xt.x, rows[it], peak, opt);
    std::vector<bool> used(tracks.size(), false);
    for (const auto& f : fronts) {
      const int best = best_track(tracks, used, f, xt.t[it], sc);
      if (best >= 0) {
        Track& tr = tracks[static_cast<std::size_t>(best)];
        used[static_cast<std::size_t>(best)] = true;
        tr.t.push_back(xt.t[it]);
        tr.x.push_back(f.x);
        const double w = 1.0 / static_cast<double>(tr.t.size());
        tr.ahead = (1 - w) * tr.ahead + w * f.ahead;
        tr.behind = (1 - w) * tr.behind + w * f.behind;
        tr.aheads.push_back(f.ahead);
        tr.behinds.push_back(f.behind);
        tr.last = it;
      } else {
        Track tr;
        tr.t = {xt.t[it]};
        tr.x = {f.x};
        tr.ahead = f.ahead;
        tr.behind = f.behind;
        tr.aheads = {f.ahead};
        tr.behinds = {f.behind};
        tr.last = it;
        tracks.push_back(tr);
        used.push_back(true);
      }
    }
    for (auto& tr : tracks)
      if (tr.open && it > tr.last + 2) tr.open = false;
  }
  return tracks;
}

// A front that the linking lost for a moment (ringing near the wall, a plateau briefly too
// short) comes back as a new track on the same line: join such pieces.
void join_pieces(std::vector<Track>& tracks, const XTField& xt, const LinkScale& sc) {
  std::sort(tracks.begin(), tracks.end(), [](const Track& a, const Track& b) { return a.t.front() < b.t.front(); });
  for (std::size_t a = 0; a < tracks.size(); ++a) {
    if (tracks[a].t.size() < 2) continue;
    for (std::size_t b = a + 1; b < tracks.size(); ++b) {
      Track& A = tracks[a];
      Track& B = tracks[b];
      if (B.t.empty() || B.t.front() < A.t.back() - 3 * (xt.t[1] - xt.t[0])) continue;
      const LineFit fa = fit_line(A.t, A.x);
      const double pred = fa.c0 + fa.c1 * B.t.front();
      if (std::abs(pred - B.x.front()) > 0.03 * sc.length) continue;
      if (std::abs(A.ahead - B.ahead) + std::abs(A.behind - B.behind) > 2 * sc.level_tol) continue;
      if (B.x.size() >= 2) {
        const LineFit fb = fit_line(B.t, B.x);
        if (fb.c1 * fa.c1 < 0) continue;
      }
      for (std::size_t k = 0; k < B.t.size(); ++k)
        if (B.t[k] > A.t.back()) {
          A.t.push_back(B.t[k]);
          A.x.push_back(B.x[k]);
          A.aheads.push_back(B.aheads[k]);
          A.behinds.push_back(B.behinds[k]);
        }
      A.last = std::max(A.last, B.last);
      B.t.clear();
      B.x.clear();
    }
  }
}

// Levels of the mature front: the mean over the second half of its life (a front that was just
// born, a reflection still forming at the wall, has not reached its plateaus yet).
double late_mean(const std::vector<double>& v) {
  const std::size_t from = v.size() / 2;
  double sum = 0;
  for (std::size_t i = from; i < v.size(); ++i) sum += v[i];
  return sum / static_cast<double>(v.size() - from);
}

// The fitted positions are then those of one fixed level, the mid level of the mature plateaus:
// the per-snapshot mid level moves whenever the plateau split near a smeared or ringing front
// changes, and a moving level is a moving position (a reflected MPM front measured 707.7 m/s
// where its 432 MPa level runs at 750 m/s, as MOL's does).
void refit_fixed_level(const Track& tr, const XTField& xt, const std::vector<std::vector<double>>& rows, double level,
                       const LineFit& fit, double length, const FrontOptions& opt, Wave& w) {
  const std::size_t nt = xt.t.size();
  std::vector<double> tt, xx;
  std::size_t it = 0;
  for (std::size_t k = 0; k < tr.t.size(); ++k) {
    while (it < nt && xt.t[it] < tr.t[k]) ++it;
    if (it >= nt) break;
    const auto [xc, d] = nearest_crossing(xt.x, rows[it], level, tr.x[k]);
    if (d < 0.03 * length) {
      tt.push_back(tr.t[k]);
      xx.push_back(xc);
    }
  }
  if (static_cast<int>(tt.size()) >= opt.min_samples && 2 * tt.size() >= tr.t.size()) {
    const LineFit f2 = robust_fit(tt, xx);
    if (f2.c1 * fit.c1 > 0) {
      w.speed = std::abs(f2.c1);
      w.speed_stderr = f2.c1_stderr;
    }
  }
}

// The kind is the stage of the material inside the front (its mid level): the elastic
// precursor overshoots sigma_s by the overstress, so its stress behind is not a safe guide.
// A front that takes the material from an austenite plateau beyond the transformation finish in
// one jump is composite (a shock that bridges several stages of the backbone).
std::string kind_of(const Wave& w, double peak, const Scene& scene) {
  std::string k = stage_of_level(0.5 * (w.stress_ahead + w.stress_behind), scene);
  const std::string kind_ahead = stage_of_level(w.stress_ahead, scene);
  const std::string kind_behind = stage_of_level(w.stress_behind, scene);
  if (kind_ahead == "austenite_elastic" && std::abs(w.stress_ahead) > 0.05 * peak &&
      (kind_behind == "martensite_elastic" || kind_behind == "plastic"))
    k = "composite";
  return k;
}

// The wave of one track.
Wave wave_of_track(const Track& tr, const XTField& xt, const std::vector<std::vector<double>>& rows, double peak,
                   const Scene& scene, const FrontOptions& opt) {
  const std::size_t nt = xt.t.size();
  const LineFit fit = robust_fit(tr.t, tr.x);
  Wave w;
  w.speed = std::abs(fit.c1);
  w.speed_stderr = fit.c1_stderr;
  const bool reflected = fit.c1 > 0;
  // The stress ahead is the side the wave runs into.
  const double ahead = late_mean(tr.aheads), behind = late_mean(tr.behinds);
  w.stress_ahead = reflected ? behind : ahead;
  w.stress_behind = reflected ? ahead : behind;
  if (opt.fixed_level_refit) refit_fixed_level(tr, xt, rows, 0.5 * (ahead + behind), fit, scene.rod.length, opt, w);
  const std::string k = kind_of(w, peak, scene);
  w.kind = reflected ? "reflected_" + k : k;
  w.born_t = tr.t.front();
  w.born_x = tr.x.front();
  if (tr.last + 2 < nt && tr.t.back() < xt.t.back()) {
    w.died_t = tr.t.back();
    w.died_x = tr.x.back();
  }
  w.samples = static_cast<int>(tr.t.size());
  return w;
}

}  // namespace

std::vector<Wave> measure_waves(const XTField& xt, const Scene& scene, const FrontOptions& opt) {
  std::vector<Wave> waves;
  const std::size_t nt = xt.t.size(), nx = xt.x.size();
  if (nt < 2 || nx < 3) return waves;
  double peak = 0;
  for (double v : xt.stress) peak = std::max(peak, std::abs(v));
  if (peak <= 0) return waves;
  LinkScale sc;
  sc.cmax = 1.5 * units::bar_speed(std::max(scene.material.E_A, scene.material.E_M), scene.rod.density);
  sc.level_tol = std::max(6.0 * opt.plateau_rel_tol, 0.08) * peak;
  sc.length = scene.rod.length;

  // Every snapshot smoothed once: the front finder and the fixed-level refit read the same rows.
  std::vector<std::vector<double>> rows(nt);
  for (std::size_t it = 0; it < nt; ++it) rows[it] = smoothed_row(xt, it, opt.smooth_frac);

  std::vector<Track> tracks = link_tracks(xt, rows, peak, sc, opt);
  join_pieces(tracks, xt, sc);
  for (const auto& tr : tracks)
    if (static_cast<int>(tr.t.size()) >= opt.min_samples) waves.push_back(wave_of_track(tr, xt, rows, peak, scene, opt));
  std::sort(waves.begin(), waves.end(), [](const Wave& a, const Wave& b) { return a.born_t < b.born_t; });
  return waves;
}

namespace {

// The increment is the level of the plateau that touches the wall (its median over the smoothed
// profile, so not the wall sample itself, the noisiest point of an MPM rod), read as late as
// possible before the next incident wave can arrive, minus the incident stress. False when no
// such plateau is there (yet).
bool read_wall_plateau(const XTField& xt, const Scene& scene, bool wall_first, double t_hit, double t_next,
                       Reflection& r) {
  const std::size_t nt = xt.t.size();
  const double t_read = t_next < xt.t.back() ? t_hit + 0.75 * (t_next - t_hit) : xt.t.back();
  std::size_t it = 0;
  while (it + 1 < nt && xt.t[it + 1] <= t_read) ++it;
  double peak = 0;
  for (double v : xt.stress) peak = std::max(peak, std::abs(v));
  const FrontOptions opt;
  if (!(wall_first && xt.t[it] > t_hit && peak > 0)) return false;
  const auto pl = plateaus(xt.x, smoothed_row(xt, it, opt.smooth_frac), opt.plateau_rel_tol * peak,
                           opt.min_plateau_frac * scene.rod.length);
  if (pl.empty() || pl.front().i0 != 0 || std::abs(pl.front().level - r.incident) < opt.min_jump_rel * peak) return false;
  r.reflected_increment = pl.front().level - r.incident;
  r.t = xt.t[it];
  return true;
}

}  // namespace

Reflection measure_reflection(const XTField& xt, const std::vector<Wave>& waves, const Scene& scene) {
  Reflection r;
  const std::size_t nt = xt.t.size(), nx = xt.x.size();
  if (nt < 3 || nx < 3) return r;
  // The first incident wave to reach the wall.
  const Wave* first = nullptr;
  double t_hit = std::numeric_limits<double>::infinity();
  for (const auto& w : waves) {
    if (w.kind.rfind("reflected_", 0) == 0 || w.speed <= 0) continue;
    const double th = w.born_t + w.born_x / w.speed;
    if (th < t_hit) { t_hit = th; first = &w; }
  }
  if (!first || t_hit >= xt.t.back()) return r;
  // Wall index: the x sample nearest the fixed end.
  const std::size_t iw = xt.x.front() <= xt.x.back() ? 0 : nx - 1;
  const double c1 = units::bar_speed(scene.material.E_A, scene.rod.density);
  // Read the wall stress a little after the hit, before anything else can arrive: the next
  // incident wave's arrival bounds the window.
  double t_next = xt.t.back();
  for (const auto& w : waves) {
    if (&w == first || w.kind.rfind("reflected_", 0) == 0 || w.speed <= 0) continue;
    const double th = w.born_t + w.born_x / w.speed;
    if (th > t_hit) t_next = std::min(t_next, th);
  }
  r.present = true;
  r.incident = first->stress_behind;
  const bool read = read_wall_plateau(xt, scene, iw == 0, t_hit, t_next, r);
  // No plateau at the wall (yet): the jump across the first reflected front (its stress behind,
  // at the wall side, minus its stress ahead).
  const Wave* refl = nullptr;
  for (const auto& w : waves)
    if (w.kind.rfind("reflected_", 0) == 0 && w.born_t >= t_hit - 0.02 * scene.rod.length / c1 &&
        (!refl || w.born_t < refl->born_t))
      refl = &w;
  if (read) {
    // the wall plateau above
  } else if (refl) {
    r.reflected_increment = refl->stress_behind - refl->stress_ahead;
    r.t = refl->born_t;
  } else {
    // No reflected front was tracked: read the mean stress over the 2% of the rod next to the wall.
    const double t_read = std::min(t_hit + 0.05 * scene.rod.length / c1, 0.5 * (t_hit + t_next));
    std::size_t it = 0;
    while (it + 1 < nt && xt.t[it] < t_read) ++it;
    double sum = 0;
    int cnt = 0;
    for (std::size_t ix = 0; ix < nx; ++ix)
      if (std::abs(xt.x[ix] - xt.x[iw]) <= 0.02 * scene.rod.length) {
        sum += xt.at(it, ix);
        ++cnt;
      }
    r.reflected_increment = sum / std::max(cnt, 1) - r.incident;
    r.t = xt.t[it];
  }
  r.eq72b = r.incident;
  double c2 = 0;
  for (const auto& w : waves)
    if (w.kind == "transformation" || w.kind == "reflected_transformation") { c2 = w.speed; break; }
  r.eq74 = c2 > 0 ? c2 / c1 * r.incident : 0.0;
  return r;
}

std::optional<LevelTrack> track_level(const XTField& xt, double level, double x0, double t0, double velocity,
                                      double t1, const FrontOptions& opt) {
  const std::size_t nt = xt.t.size(), nx = xt.x.size();
  if (nt < 2 || nx < 3 || !(t1 > t0)) return std::nullopt;
  const double L = xt.x.back() - xt.x.front();
  // Skip the first tenth of the life (the wave is still forming where it is born).
  const double from = t0 + 0.1 * (t1 - t0);
  std::vector<double> tt, xx;
  for (std::size_t it = 0; it < nt; ++it) {
    const double t = xt.t[it];
    if (t < from || t > t1) continue;
    // The crossing nearest the predicted position, within a window that grows with the distance
    // travelled (the predicted speed is the key wave's, not this field's).
    const double pred = x0 + velocity * (t - t0);
    const double win = 0.05 * L + 0.5 * std::abs(velocity) * (t - t0);
    const auto [xc, d] = nearest_crossing(xt.x, smoothed_row(xt, it, opt.level_smooth_frac), level, pred);
    if (d <= win) {
      tt.push_back(t);
      xx.push_back(xc);
    }
  }
  if (static_cast<int>(tt.size()) < opt.min_samples) return std::nullopt;
  const LineFit fit = robust_fit(tt, xx);
  // The level must move the way the key wave moves.
  if (fit.c1 * velocity <= 0.0) return std::nullopt;
  LevelTrack r;
  r.speed = std::abs(fit.c1);
  r.speed_stderr = fit.c1_stderr;
  r.samples = static_cast<int>(tt.size());
  return r;
}

}  // namespace smawave
