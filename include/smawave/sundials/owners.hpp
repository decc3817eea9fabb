#pragma once
// SUNDIALS at the boundary, part 1: the move-only RAII owners of every SUNDIALS object smawave
// creates (context, serial vectors, dense matrices, linear and nonlinear solvers, integrator
// memories, MRI inner steppers, Butcher tables). Each owner destroys its handle exactly once,
// with the handle's own destroy function (core/handle.hpp). Used by the point integrators
// (src/point), the MOL rod (src/rod/mol) and the CVODES sensitivities (src/calibrate).
//
// SUNDIALS declares a C++ namespace ::sundials of its own (sundials_context.hpp): inside namespace
// smawave, sundials:: names this layer; elsewhere write smawave::sundials.
//
// Contract: an owner is empty (get() == nullptr, false in a test) until a handle is given; a
// factory below that returns an owner never returns an empty one (it throws SolverError).
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>
#include <sundials/sundials_nonlinearsolver.h>

#include <string>

#include "smawave/core/handle.hpp"

namespace smawave::sundials {

template <class T, void (*Destroy)(T)>
using Owner = Handle<T, Destroy>;

inline void free_context(SUNContext c) { SUNContext_Free(&c); }
inline void free_nvector(N_Vector v) { N_VDestroy(v); }
inline void free_matrix(SUNMatrix m) { SUNMatDestroy(m); }
inline void free_linsol(SUNLinearSolver s) { SUNLinSolFree(s); }
inline void free_nonlinsol(SUNNonlinearSolver s) { SUNNonlinSolFree(s); }

using Context = Owner<SUNContext, free_context>;
using Matrix = Owner<SUNMatrix, free_matrix>;
using LinSol = Owner<SUNLinearSolver, free_linsol>;
using NonlinSol = Owner<SUNNonlinearSolver, free_nonlinsol>;

// A vector owner that also reads as the N_Vector it owns (SUNDIALS calls take it as is).
class NVector : public Owner<N_Vector, free_nvector> {
 public:
  using Owner<N_Vector, free_nvector>::Owner;
  operator N_Vector() const noexcept { return get(); }
  double* data() const noexcept { return N_VGetArrayPointer(get()); }
  sunindextype size() const noexcept { return N_VGetLength(get()); }
};

// Integrator memory (void*), freed by the integrator's *Free(void**): ARKStepFree, ERKStepFree,
// MRIStepFree, CVodeFree. The aliases live with the integrator headers' users.
template <void (*Free)(void**)>
inline void free_memory(void* m) { Free(&m); }
template <void (*Free)(void**)>
using Memory = Owner<void*, free_memory<Free>>;

// The SUNDIALS context of one integrator object. Failure: SolverError(solver, "SUNContext_Create").
Context make_context(const std::string& solver = "sundials");

// A serial vector of n entries. Failure: SolverError(solver, "N_VNew_Serial", -1, "SUN_ERR_MEM").
NVector make_serial(sunindextype n, SUNContext ctx, const std::string& solver);

}  // namespace smawave::sundials
