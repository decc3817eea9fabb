#pragma once
// Front analysis shared by the MPM and MOL rods (and applicable to the reference's samples).
//
// Each x-t snapshot is smoothed (moving average) and split into stress plateaus (runs whose stress varies by less than
// plateau_rel_tol of the peak stress over at least min_plateau_frac of the rod); between two
// plateaus lies a front, placed where the profile crosses the mid level of the two plateaus.
// Fronts are linked across snapshots into tracks (same direction, predicted position, matching
// levels), and each track's position is fitted against time by least squares (GSL gsl_fit_linear)
// with the standard error of the slope. A track's kind follows from the stress it brings the
// material to, against the scene's thresholds.
#include <optional>
#include <vector>

#include "smawave/core/result.hpp"
#include "smawave/scene/scene.hpp"

namespace smawave {

struct FrontOptions {
  double smooth_frac = 0.01;       // moving-average half width, as a fraction of the rod length
  double plateau_rel_tol = 0.04;   // stress variation inside a plateau, relative to the peak;
                                   // neighbouring plateaus within twice this are merged
  double min_plateau_frac = 0.02;  // shortest plateau, as a fraction of the rod length
  double min_jump_rel = 0.08;      // smallest jump between plateaus (relative to the peak)
  int min_samples = 4;             // tracks seen at fewer snapshots are not reported
  bool fixed_level_refit = true;   // refit each track on the crossings of its mature mid level
  double level_smooth_frac = 0.01;  // track_level's smoothing: as wide as the plateaus' for a fan
                                    // or a relaxation tail (against MPM ringing); narrower for a
                                    // steep front whose shape changes (a wide window shifts its
                                    // crossing as it runs into a fan)
};

// A front found in one snapshot.
struct FrontSample {
  double x = 0.0;       // m, where the profile crosses the mid level
  double ahead = 0.0;   // Pa, plateau on the x < front side (toward the fixed end)
  double behind = 0.0;  // Pa, plateau on the x > front side (toward the loaded end)
};

// The fronts of one profile (x increasing), in order of x.
std::vector<FrontSample> find_fronts(const std::vector<double>& x, const std::vector<double>& stress,
                                     double peak, const FrontOptions& opt = {});

// Stage name of the stress level `stress` (Pa) for the scene's material at its nominal rate.
std::string stage_of_level(double stress, const Scene& scene);

// Measure the wave table of a rod result from its x-t field.
std::vector<Wave> measure_waves(const XTField& xt, const Scene& scene, const FrontOptions& opt = {});

// Measure the reflection at the fixed end from the x-t field and the measured waves:
// incident stress, the increment at the wall after the first reflection, eqs. (72b) and (74).
Reflection measure_reflection(const XTField& xt, const std::vector<Wave>& waves, const Scene& scene);

// Speed of one stress level's crossing, followed from (t0, x0) along x0 + velocity (t - t0) up
// to t1 (the nearest crossing of the smoothed profile in each snapshot, robust line fit). This
// measures a wave that has no plateau on one side (a fan, or the relaxation tail behind a viscous
// front), which find_fronts cannot bound; nullopt when fewer than min_samples snapshots cross the
// level near the path or the level does not move with the wave.
struct LevelTrack {
  double speed = 0.0, speed_stderr = 0.0;  // m/s
  int samples = 0;
};
std::optional<LevelTrack> track_level(const XTField& xt, double level, double x0, double t0, double velocity,
                                      double t1, const FrontOptions& opt = {});

// Linear least-squares fit y = c0 + c1 x with the standard error of c1 (GSL).
struct LineFit {
  double c0 = 0.0, c1 = 0.0, c1_stderr = 0.0;
};
LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y);

}  // namespace smawave
