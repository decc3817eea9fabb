#pragma once
// Compiled serial N_Vector operations (part of the SUNDIALS boundary, src/sundials).
//
// The serial N_Vector of the SUNDIALS 6.4 package this project builds against runs its vector
// kernels unoptimised (its shared library's kernels keep every value on the stack: about 15
// instructions per element of N_VLinearSum), and in the batched point integration ARKODE's
// vector operations over all points were half of the instructions (docs/perf/point.md).
// use_compiled_serial_ops(v) replaces v's arithmetic operations (linear sum, scale, constant,
// abs, inverse, min, linear combination, scale-add-multi) by this layer's own, compiled with the
// project's flags. Each computes the same expression per element in the same order as SUNDIALS'
// own (including N_VLinearSum's special cases a = +-1, b = +-1, a = +-b and the in-place
// forms, and the generic fallbacks of the fused operations), so results are bit-identical.
// Clones of v (every vector a SUNDIALS integrator makes from it) copy the operations.
#include <sundials/sundials_nvector.h>

namespace smawave::sundials {

void use_compiled_serial_ops(N_Vector v) noexcept;

}  // namespace smawave::sundials
