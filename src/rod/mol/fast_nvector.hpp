#pragma once
// The MOL rod's vectors with the SUNDIALS layer's compiled serial operations
// (smawave/sundials/serial_ops.hpp: Debian's SUNDIALS 6.4.1 runs its own unoptimised); vectors
// cloned from them (every vector ARKODE and CVODE allocate) inherit them.
#include <nvector/nvector_serial.h>

#include "smawave/sundials/owners.hpp"
#include "smawave/sundials/serial_ops.hpp"

namespace smawave::mol {

inline void use_fast_ops(N_Vector v) noexcept {
  sundials::use_compiled_serial_ops(v, sundials::LinearSum::plain);
}

// A serial vector of n entries with the fast operations (and so every clone the integrators
// make of it). Failure: SolverError("mol", "N_VNew_Serial").
inline sundials::NVector fast_vector(sunindextype n, SUNContext ctx) {
  sundials::NVector v = sundials::make_serial(n, ctx, "mol");
  use_fast_ops(v);
  return v;
}

}  // namespace smawave::mol
