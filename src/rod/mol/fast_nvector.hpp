#pragma once
// Faster serial N_Vector operations for the MOL rod. Debian's SUNDIALS 6.4.1 packages are built
// without optimisation (N_VWSqrSumLocal_Serial keeps its loop counter and sum on the stack: ~20
// instructions per element), and the integrators spend a third to a half of their time in these
// loops. use_fast_ops() replaces the hot operations of one serial vector by the same loops
// compiled here (-O3); vectors cloned from it (every vector ARKODE and CVODE allocate) inherit
// them. The arithmetic is the same as SUNDIALS' (sums left to right), and the fused operations
// that SUNDIALS leaves off by default are supplied with the same order of operations as the
// fallback they replace.
#include <nvector/nvector_serial.h>

#include "smawave/sundials/owners.hpp"

namespace smawave::mol {

void use_fast_ops(N_Vector v) noexcept;

// A serial vector of n entries with the fast operations (and so every clone the integrators
// make of it). Failure: SolverError("mol", "N_VNew_Serial").
inline sundials::NVector fast_vector(sunindextype n, SUNContext ctx) {
  sundials::NVector v = sundials::make_serial(n, ctx, "mol");
  use_fast_ops(v);
  return v;
}

}  // namespace smawave::mol
