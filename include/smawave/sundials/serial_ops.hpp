#pragma once
// Compiled serial N_Vector operations (part of the SUNDIALS boundary, src/sundials).
//
// The serial N_Vector of Debian's SUNDIALS 6.4.1 packages runs its vector kernels unoptimised
// (every value kept on the stack: about 15-20 instructions per element), and the integrators
// spend a third to a half of their time in them: the MOL rod (docs/perf/mol.md) and the batched
// point integration (docs/perf/point.md).
// use_compiled_serial_ops(v) replaces v's arithmetic operations (linear sum, scale, constant,
// product, quotient, add-constant, abs, inverse, min, compare, dot product, max norm, WRMS norm,
// linear combination, scale-add-multi) by this layer's own, compiled with the project's flags.
// Each computes the same expression per element in the same order as SUNDIALS' own (including
// N_VLinearSum's special cases a = +-1, b = +-1, a = +-b and the in-place forms, and the generic
// fallbacks of the fused operations), so results are bit-identical (LinearSum::plain below
// aside). Clones of v (every vector a SUNDIALS integrator makes from it) copy the operations.
// Used by the point integrators (LinearSum::sundials) and the MOL rod (rod/mol/fast_nvector.hpp,
// LinearSum::plain). A vector that is not serial is left as it is.
#include <sundials/sundials_nvector.h>

namespace smawave::sundials {

// LinearSum::plain: z = a x + b y for every a, b (what the MOL rod has always used; it differs
// from SUNDIALS' rounding where a = +-b, and moving it would move the MOL validation outputs).
enum class LinearSum { sundials, plain };
void use_compiled_serial_ops(N_Vector v, LinearSum form = LinearSum::sundials) noexcept;

}  // namespace smawave::sundials
