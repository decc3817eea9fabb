#pragma once
// SUNDIALS at the boundary: the ARKODE/CVODE memories and flag checks (private to the point
// layer), on the shared owners of smawave/point/sundials_owners.hpp.
#include <cstdlib>
#include <exception>
#include <string>
#include <utility>

#include <arkode/arkode_arkstep.h>
#include <arkode/arkode_erkstep.h>
#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "smawave/core/error.hpp"
#include "smawave/core/handle.hpp"
#include "smawave/point/sundials_owners.hpp"
#include "smawave/point/integrator.hpp"

namespace smawave::detail {

inline void free_arkode(void* mem) { ARKStepFree(&mem); }
inline void free_erk(void* mem) { ERKStepFree(&mem); }
inline void free_cvode(void* mem) { CVodeFree(&mem); }
using ArkMem = Owner<void*, free_arkode>;
using ErkMem = Owner<void*, free_erk>;
using CvMem = Owner<void*, free_cvode>;

// Exception raised inside a C callback: stored and rethrown after the SUNDIALS call returns.
struct CallbackGuard {
  std::exception_ptr error;
  void rethrow_if_any() {
    if (error) std::rethrow_exception(std::exchange(error, nullptr));
  }
};

// Options shared by the per-point and the batched ARKODE integrators; check(flag, fn) throws.
template <class Check>
void configure_arkstep(void* a, const PointIntegratorOptions& o, Check&& check) {
  if (!o.butcher_table.empty())
    check(ARKStepSetTableName(a, o.butcher_table.c_str(), "ARKODE_ERK_NONE"), "ARKStepSetTableName");
  else if (o.order > 0)
    check(ARKStepSetOrder(a, o.order), "ARKStepSetOrder");
  check(ARKStepSetMaxNumSteps(a, o.max_steps), "ARKStepSetMaxNumSteps");
  if (o.fixed_step > 0.0) check(ARKStepSetFixedStep(a, o.fixed_step), "ARKStepSetFixedStep");
  check(ARKStepSetErrFile(a, nullptr), "ARKStepSetErrFile");  // SolverError reports instead
}
template <class Check>
void configure_erkstep(void* a, const PointIntegratorOptions& o, Check&& check) {
  if (!o.butcher_table.empty())
    check(ERKStepSetTableName(a, o.butcher_table.c_str()), "ERKStepSetTableName");
  else if (o.order > 0)
    check(ERKStepSetOrder(a, o.order), "ERKStepSetOrder");
  check(ERKStepSetMaxNumSteps(a, o.max_steps), "ERKStepSetMaxNumSteps");
  if (o.fixed_step > 0.0) check(ERKStepSetFixedStep(a, o.fixed_step), "ERKStepSetFixedStep");
  check(ERKStepSetErrFile(a, nullptr), "ERKStepSetErrFile");
}

}  // namespace smawave::detail
