#pragma once
// The material point method rod of the paper, section 2.6 (issue [mpm]).
#include "smawave/core/fields.hpp"
#include "smawave/core/result.hpp"
#include "smawave/rod/registry.hpp"
#include "smawave/scene/scene.hpp"

namespace smawave {
// Run the scene with the MPM rod (docs/mpm.md). Throws InputError for a scene the MPM rod
// cannot run (unknown variant names, a step above the stable limit without solver.force_dt,
// ...) and SolverError when the run fails (non-finite values, a point integrator failure).
// fields: the sink of output.fields (nullptr: none), fed as the run goes.
RodResult run_mpm(const Scene& scene, FieldSink* fields = nullptr);
// The names of the variants (solver.mpm_update, mpm_shape, ...): rod/registry.hpp.
}  // namespace smawave
