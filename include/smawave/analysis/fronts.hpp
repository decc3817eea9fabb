#pragma once
// Front analysis shared by the MPM and MOL rods (and applied to the reference's samples):
// find the fronts between stress plateaus in an x-t field, fit position against time (GSL,
// with standard error), and read the stress levels ahead and behind each front.
#include <vector>

#include "smawave/core/result.hpp"
#include "smawave/scene/scene.hpp"

namespace smawave {

struct FrontOptions {
  double plateau_rel_tol = 0.02;   // relative stress variation accepted inside a plateau
  double min_jump_rel = 0.03;      // smallest jump (relative to the peak stress) that is a front
  int min_samples = 4;             // fronts seen at fewer times are not fitted
};

// Measure the wave table of a rod result from its x-t field.
std::vector<Wave> measure_waves(const XTField& xt, const Scene& scene, const FrontOptions& opt = {});

}  // namespace smawave
