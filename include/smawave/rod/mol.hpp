#pragma once
// The method-of-lines rod on SUNDIALS (issue [mol]).
#include "smawave/core/fields.hpp"
#include "smawave/core/result.hpp"
#include "smawave/rod/registry.hpp"
#include "smawave/scene/scene.hpp"

namespace smawave {
// fields: the sink of output.fields (nullptr: none), fed as the run goes.
RodResult run_mol(const Scene& scene, FieldSink* fields = nullptr);
}  // namespace smawave
