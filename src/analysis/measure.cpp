// Measuring in one place (include/smawave/analysis/measure.hpp): the wave table, the reflection
// and the cross-correlation speeds of one run, and the matching of several runs of one scene.
#include "smawave/analysis/measure.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "smawave/analysis/fronts.hpp"
#include "smawave/analysis/resolution.hpp"

namespace smawave::analysis {

bool is_reflected(const Wave& w) { return w.kind.rfind("reflected_", 0) == 0; }

namespace {

// Front tracking of wave w between its passages at the gauges of g (the first passage predicted
// from its birth and speed); w's own speed when that window has no track.
double window_speed(const XTField& xt, const Wave& w, const GaugeSpeed& g) {
  const double t_a = w.born_t + std::abs(g.x_first - w.born_x) / w.speed;
  const double vel = is_reflected(w) ? w.speed : -w.speed;
  FrontOptions steep;
  steep.level_smooth_frac = 0.0025;
  if (auto lt = track_level(xt, 0.5 * (w.stress_ahead + w.stress_behind), g.x_first, t_a, vel, t_a + g.shift, steep))
    return lt->speed;
  return w.speed;
}

}  // namespace

Measurements measure(const RodResult& r, const Scene& s, const MeasureOptions& what) {
  Measurements m;
  m.exact = r.solver == "reference";
  if (m.exact) {
    m.waves = r.exact_waves;
    m.reflection = r.exact_reflection;
  } else {
    if (!r.xt.t.empty()) m.waves = measure_waves(r.xt, s);
    flag_unresolved(m.waves, s);
  }
  // The reference without an exact reflection is read off its x-t field like the others.
  if (!m.reflection.present && !r.xt.t.empty()) m.reflection = measure_reflection(r.xt, m.waves, s);
  if (!what.xcorr) return m;
  for (const auto& w : m.waves) {
    m.xcorr.push_back(wave_speed_from_gauges(r.gauges, w, s.rod.length, s.output.end_time));
    const GaugeSpeed& g = m.xcorr.back();
    m.window_speed.push_back(!m.exact && g.ok ? window_speed(r.xt, w, g) : w.speed);
  }
  return m;
}

bool significant(const Wave& w, double peak, double end_time, double min_jump_rel) {
  if (std::abs(w.stress_behind - w.stress_ahead) < min_jump_rel * peak) return false;
  if (w.born_t > 0.9 * end_time) return false;
  if (w.died_t && *w.died_t - w.born_t < 0.05 * end_time) return false;
  return w.speed > 0;
}

int match_wave(const Wave& key, const std::vector<Wave>& measured, std::vector<bool>& used, double peak,
               double length, double end_time) {
  int best = -1;
  double best_cost = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < measured.size(); ++i) {
    if (used[i]) continue;
    const Wave& m = measured[i];
    if (is_reflected(m) != is_reflected(key)) continue;
    const double dlev = (std::abs(m.stress_ahead - key.stress_ahead) + std::abs(m.stress_behind - key.stress_behind)) / peak;
    if (dlev > 0.25) continue;
    const double cost = dlev + std::abs(m.born_t - key.born_t) / end_time + std::abs(m.born_x - key.born_x) / length +
                        (m.kind == key.kind ? 0.0 : 0.3);
    if (cost < best_cost && cost < 1.0) {
      best_cost = cost;
      best = static_cast<int>(i);
    }
  }
  if (best >= 0) used[static_cast<std::size_t>(best)] = true;
  return best;
}

const Wave* Comparison::wave(const RunView& run, std::size_t k) const {
  auto it = match.find(run.solver);
  if (it == match.end() || it->second[k] < 0) return nullptr;
  return &run.measured->waves[static_cast<std::size_t>(it->second[k])];
}

namespace {

// Scene facts from the key run: the length and end time are the same for every solver.
void scene_facts(const XTField& xt, Comparison& c) {
  if (!xt.x.empty()) c.length = std::max(xt.x.back(), 1e-9);
  if (!xt.t.empty()) c.end_time = std::max(xt.t.back(), 1e-12);
  c.peak = 0;
  for (double v : xt.stress) c.peak = std::max(c.peak, std::abs(v));
  if (!(c.peak > 0)) c.peak = 1.0;
}

// Every run's waves matched to the keys (the key run's own waves are the keys themselves).
void match_keys(const std::vector<RunView>& runs, const RunView& kr, Comparison& c) {
  for (const auto& run : runs) {
    const auto& waves = run.measured->waves;
    std::vector<bool> used(waves.size(), false);
    std::vector<int> m(c.keys.size(), -1);
    for (std::size_t k = 0; k < c.keys.size(); ++k)
      m[k] = run.solver == c.key ? static_cast<int>(c.keys[k])
                                 : match_wave(kr.measured->waves[c.keys[k]], waves, used, c.peak, c.length, c.end_time);
    c.match[run.solver] = m;
  }
}

// When a run's front tracker finds no plateau-bounded front for a key wave (a fan, or a viscous
// front whose relaxation tail leaves no plateau behind it), every run but the exact key is
// measured the same other way: the speed of the key wave's mid level.
void level_speeds(const std::vector<RunView>& runs, const RunView& kr, Comparison& c) {
  c.level_all.assign(c.keys.size(), false);
  for (std::size_t k = 0; k < c.keys.size(); ++k)
    for (const auto& run : runs)
      if (run.solver != c.key && !c.wave(run, k)) c.level_all[k] = true;
  for (const auto& run : runs) {
    auto& speeds = c.level_speed[run.solver];
    speeds.assign(c.keys.size(), std::nullopt);
    for (std::size_t k = 0; k < c.keys.size(); ++k) {
      if (c.wave(run, k) && (!c.level_all[k] || run.solver == c.key)) continue;
      const Wave& kw = kr.measured->waves[c.keys[k]];
      const double mid = 0.5 * (kw.stress_ahead + kw.stress_behind);
      const double t1 = kw.died_t ? *kw.died_t : c.end_time;
      const double vel = is_reflected(kw) ? kw.speed : -kw.speed;
      if (auto lt = track_level(run.result->xt, mid, kw.born_x, kw.born_t, vel, t1)) speeds[k] = lt->speed;
    }
  }
}

}  // namespace

Comparison compare(const std::vector<RunView>& runs, const std::string& key, double min_jump_rel) {
  Comparison c;
  c.key = key;
  const auto kit = std::find_if(runs.begin(), runs.end(), [&](const RunView& r) { return r.solver == key; });
  if (kit == runs.end()) return c;
  const RunView& kr = *kit;
  scene_facts(kr.result->xt, c);
  const auto& kw = kr.measured->waves;
  for (std::size_t i = 0; i < kw.size(); ++i)
    if (significant(kw[i], c.peak, c.end_time, min_jump_rel)) c.keys.push_back(i);
  match_keys(runs, kr, c);
  level_speeds(runs, kr, c);
  return c;
}

}  // namespace smawave::analysis
