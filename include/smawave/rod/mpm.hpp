#pragma once
// The material point method rod of the paper, section 2.6 (issue [mpm]).
#include "smawave/core/result.hpp"
#include "smawave/scene/scene.hpp"

namespace smawave {
RodResult run_mpm(const Scene& scene);
}  // namespace smawave
