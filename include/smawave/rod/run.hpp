#pragma once
// Dispatch a scene to its rod solver ([solver] rod = "mpm" | "mol" | "reference").
#include "smawave/core/result.hpp"
#include "smawave/scene/scene.hpp"

namespace smawave {
RodResult run_rod(const Scene& scene);
}  // namespace smawave
