#pragma once
// Exact characteristic/Riemann reference for the rod (issue [reference]).
#include "smawave/core/result.hpp"
#include "smawave/scene/scene.hpp"

namespace smawave {

// Solve the scene exactly (front tracking on a piecewise-linear backbone) and sample it at the
// scene's output times and gauges. Throws InputError/SolverError when the scene leaves the
// reference's validity (and says where and when).
RodResult run_reference(const Scene& scene);

}  // namespace smawave
