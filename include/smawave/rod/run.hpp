#pragma once
// Dispatch a scene to its rod solver ([solver] rod = "mpm" | "mol" | "reference").
#include "smawave/core/fields.hpp"
#include "smawave/core/result.hpp"
#include "smawave/scene/scene.hpp"

namespace smawave {
// fields: the sink of output.fields (nullptr: none; MPM and MOL), fed as the run goes.
RodResult run_rod(const Scene& scene, FieldSink* fields = nullptr);
}  // namespace smawave
