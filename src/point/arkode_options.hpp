#pragma once
// The ARKODE options shared by the per-point and the batched point integrators (private to the
// point layer); the owners, flag checks and callback guard are the SUNDIALS layer's
// (include/smawave/sundials/).
#include "smawave/point/integrator.hpp"
#include "smawave/sundials/arkode.hpp"
#include "smawave/sundials/callback.hpp"
#include "smawave/sundials/check.hpp"
#include "smawave/sundials/cvode.hpp"
#include "smawave/sundials/owners.hpp"

namespace smawave::detail {

using sundials::ArkMem;
using sundials::CallbackGuard;
using sundials::Context;
using sundials::CvMem;
using sundials::ErkMem;
using sundials::Family;
using sundials::LinSol;
using sundials::Matrix;
using sundials::NVector;
using sundials::NonlinSol;
using sundials::make_context;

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
