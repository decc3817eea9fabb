#pragma once
// Move-only RAII owners of the SUNDIALS objects every integrator layer uses (context, serial
// vectors, dense matrices and linear solvers), the context factory, and the copy of a malloc'ed
// return-flag name: shared by the point integrators (src/point/sundials_util.hpp, which adds the
// ARKODE/CVODE memories and the flag checks) and the CVODES sensitivities (src/calibrate).
#include <cstdlib>
#include <string>

#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>

#include "smawave/core/error.hpp"
#include "smawave/core/handle.hpp"

namespace smawave::detail {

// Owner of one SUNDIALS handle with a destroy function (core/handle.hpp).
template <class T, void (*Destroy)(T)>
using Owner = Handle<T, Destroy>;

inline void free_context(SUNContext c) { SUNContext_Free(&c); }
inline void free_nvector(N_Vector v) { N_VDestroy(v); }
inline void free_matrix(SUNMatrix m) { SUNMatDestroy(m); }
inline void free_linsol(SUNLinearSolver s) { SUNLinSolFree(s); }

using Context = Owner<SUNContext, free_context>;
using NVector = Owner<N_Vector, free_nvector>;
using Matrix = Owner<SUNMatrix, free_matrix>;
using LinSol = Owner<SUNLinearSolver, free_linsol>;

inline Context make_context() {
  SUNContext c = nullptr;
  if (SUNContext_Create(nullptr, &c) != 0 || !c)
    throw SolverError("sundials", "SUNContext_Create", -1, "SUN_ERR", 0.0);
  return Context(c);
}

// Names returned by *GetReturnFlagName are malloc'ed: copy and free.
inline std::string take_name(char* s) {
  std::string r = s ? s : "UNKNOWN";
  std::free(s);
  return r;
}

}  // namespace smawave::detail
