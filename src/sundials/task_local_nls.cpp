// The task-local SUNNonlinearSolver shell (see task_local_nls.hpp).
#include "smawave/sundials/task_local_nls.hpp"

#include <arkode/arkode_arkstep.h>
#include <cvode/cvode.h>

#include <new>
#include <utility>

namespace smawave {

bool stage_system(StageOwner owner, void* mem, StageSystem& out) {
  N_Vector pred = nullptr, z = nullptr, Fi = nullptr, sv = nullptr;
  void* ud = nullptr;
  double rl1 = 0.0;
  if (owner == StageOwner::arkstep) {
    if (ARKStepGetNonlinearSystemData(mem, &out.t, &pred, &z, &Fi, &out.gamma, &sv, &ud) != ARK_SUCCESS)
      return false;
    out.ssign = 1.0;
  } else {
    if (CVodeGetNonlinearSystemData(mem, &out.t, &pred, &z, &Fi, &out.gamma, &rl1, &sv, &ud) != CV_SUCCESS)
      return false;
    out.ssign = -rl1;
  }
  out.pred = N_VGetArrayPointer(pred);
  out.s = N_VGetArrayPointer(sv);
  return out.pred && out.s;
}

namespace {

TaskLocalSolver* solver(SUNNonlinearSolver n) { return static_cast<TaskLocalSolver*>(n->content); }

int nls_solve(SUNNonlinearSolver S, N_Vector zpred, N_Vector zcor, N_Vector w, realtype tol,
              booleantype, void* mem) {
  TaskLocalSolver* s = solver(S);
  return s->guard([&] { return s->solve(zpred, zcor, w, tol, mem); }, SUN_NLS_EXT_FAIL);
}

}  // namespace

TaskLocalNls::TaskLocalNls(SUNContext ctx, TaskLocalSolver& s) {
  nls_ = SUNNonlinSolNewEmpty(ctx);
  if (!nls_) throw std::bad_alloc();
  nls_->content = &s;
  nls_->ops->gettype = [](SUNNonlinearSolver) { return SUNNONLINEARSOLVER_ROOTFIND; };
  nls_->ops->solve = nls_solve;
  // The system, the test and the linear solve are the solver's own.
  nls_->ops->setsysfn = [](SUNNonlinearSolver, SUNNonlinSolSysFn) { return SUN_NLS_SUCCESS; };
  nls_->ops->setctestfn = [](SUNNonlinearSolver, SUNNonlinSolConvTestFn, void*) { return SUN_NLS_SUCCESS; };
  nls_->ops->setmaxiters = [](SUNNonlinearSolver n, int k) {
    solver(n)->max_iters = k;
    return SUN_NLS_SUCCESS;
  };
  nls_->ops->getnumiters = [](SUNNonlinearSolver n, long* k) {
    *k = solver(n)->last_iters;
    return SUN_NLS_SUCCESS;
  };
  nls_->ops->getnumconvfails = [](SUNNonlinearSolver n, long* k) {
    *k = solver(n)->last_fails;
    return SUN_NLS_SUCCESS;
  };
  nls_->ops->free = nullptr;  // freed by the destructor
}

TaskLocalNls::~TaskLocalNls() {
  if (!nls_) return;
  nls_->content = nullptr;
  SUNNonlinSolFreeEmpty(nls_);
}

}  // namespace smawave
