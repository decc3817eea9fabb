#pragma once
// The registry of rod solvers ([solver] rod = "mpm" | "mol" | "reference") and the dispatch of a
// scene to its solver. Each entry names the case keys its variants read (for `smawave keys` and
// docs/architecture.md) and the function that runs it.
#include <span>
#include <string>

#include "smawave/core/fields.hpp"
#include "smawave/core/result.hpp"
#include "smawave/rod/registry.hpp"
#include "smawave/scene/scene.hpp"

namespace smawave {

struct RodSolverEntry {
  RodSolver id;
  std::string_view name;
  std::span<const std::string_view> variants;  // the [solver] keys that choose its variants
  bool has_fields;                             // cells or particles to write (output.fields)
  RodResult (*run)(const Scene&, FieldSink*);
};
std::span<const RodSolverEntry> rod_solvers();
const std::vector<std::string>& rod_solver_names();
std::string name_of(RodSolver id);
inline std::span<const RodSolverEntry> registry_of(RodSolver) { return rod_solvers(); }

// fields: the sink of output.fields (nullptr: none; MPM and MOL), fed as the run goes.
RodResult run_rod(const Scene& scene, FieldSink* fields = nullptr);
}  // namespace smawave
