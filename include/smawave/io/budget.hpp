#pragma once
// What a run will cost, estimated from the scene before anything is allocated or solved, and
// checked against the scene's [limits] (docs/reliability.md). A run past a limit is bad input
// (exit 2) whose message gives the estimate, the key that drives it and the limit's key:
//   rod.cells = 100000000: needs about 38 GiB for the particle state; the limit is 4 GiB
//   (raise limits.memory_GiB if you mean it)
#include <string>

#include "smawave/scene/scene.hpp"

namespace smawave::io {

enum class RunKind { rod, point };

struct CostEstimate {
  double bytes = 0.0;          // the largest memory the run holds at once
  double steps = 0.0;          // time steps (rod) or integrator calls (point)
  double cell_steps = 0.0;     // cells (particles) x steps
  std::string bytes_key;       // the key that drives the largest memory component
  std::string bytes_what;      // that component ("the x-t field", ...)
  std::string steps_key;       // the key that drives the step count
  double disk_bytes = 0.0;     // the full fields (output.fields = "hdf5"), uncompressed
  std::string disk_key;        // the key that drives them
};

CostEstimate estimate_cost(const Scene& s, RunKind kind);

// Throws InputError when the estimate exceeds a limit of s.limits.
void check_budget(const Scene& s, RunKind kind);

}  // namespace smawave::io
