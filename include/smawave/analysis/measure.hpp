#pragma once
// Measuring in one place: what every table, report and summary reads about the waves of a run.
//
//   measure(result, scene, what) -> Measurements    called once per run (workflows::run)
//     the wave table: the reference's exact waves, or fronts tracked on the x-t field (fronts.hpp,
//     then flag_unresolved); the reflection at the fixed end; with what.xcorr, per wave, its
//     speed from two gauges (xcorr.hpp) and the front-tracking speed over the same window.
//   compare(runs, key, min_jump_rel) -> Comparison  once per validation scene
//     the key waves (the key solver's significant waves), each matched in every other run
//     (match_wave), and where a run's front tracker found no plateau-bounded front for a key
//     wave, the speed of the key wave's mid level in that run (track_level).
// Nothing here writes or formats: the tables (workflows/validate) and the writers (io) read these.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "smawave/analysis/xcorr.hpp"
#include "smawave/core/result.hpp"
#include "smawave/scene/scene.hpp"

namespace smawave::analysis {

struct MeasureOptions {
  bool xcorr = false;  // also measure every wave by gauge cross-correlation (validate)
};

struct Measurements {
  bool exact = false;                // the waves and reflection are the reference's exact ones
  std::vector<Wave> waves;           // the wave table (summary.json's "waves")
  Reflection reflection;             // at the fixed end (summary.json's "reflection")
  // With MeasureOptions::xcorr, one entry per wave (else empty):
  std::vector<GaugeSpeed> xcorr;     // speed between the two gauges farthest apart it crosses
  // m/s: front tracking over the gauges' window (from the passage at the first gauge to that at
  // the second: a wave whose speed changes in its life has another mean speed over its whole
  // track); the exact speed for exact waves; the wave's own speed when the window has no track.
  std::vector<double> window_speed;
};

// The measurements of one run of `scene` (the scene it ran, after every override).
Measurements measure(const RodResult& r, const Scene& scene, const MeasureOptions& what = {});

// One finished run of a scene, for compare(): the solver's name, its fields and its measurements.
struct RunView {
  std::string solver;
  const RodResult* result = nullptr;
  const Measurements* measured = nullptr;
};

struct Comparison {
  std::string key;                   // the solver whose waves are the keys
  double length = 1.0, end_time = 1.0, peak = 1.0;  // m, s, Pa: from the key run's x-t field
  std::vector<std::size_t> keys;     // indices into the key run's waves
  // Per solver, per key: the index of the matched wave in that run's waves, or -1.
  std::map<std::string, std::vector<int>> match;
  // Per key: some run other than the key has no matched wave, so every run but the key is timed
  // by the key wave's mid level.
  std::vector<bool> level_all;
  // Per solver, per key: the speed of the key wave's mid level in that run (m/s), measured where
  // the run has no matched wave or level_all holds; nullopt where not measured or not found.
  std::map<std::string, std::vector<std::optional<double>>> level_speed;

  const Wave* wave(const RunView& run, std::size_t k) const;  // the matched wave or nullptr
};

// runs: the runs that succeeded, in the table's solver order; key: one of them.
Comparison compare(const std::vector<RunView>& runs, const std::string& key, double min_jump_rel);

// The waves that become rows: a jump of at least min_jump_rel of the peak, born early enough and
// living long enough to be measured.
bool significant(const Wave& w, double peak, double end_time, double min_jump_rel);

// Index into `measured` of the wave that corresponds to `key` (same kind preferred, nearest
// levels, birth), or -1; `used` marks waves already taken.
int match_wave(const Wave& key, const std::vector<Wave>& measured, std::vector<bool>& used, double peak,
               double length, double end_time);

bool is_reflected(const Wave& w);

}  // namespace smawave::analysis
