#pragma once
// A task-local SUNNonlinearSolver: the implicit stage of ARKStep or CVODE solved block by block,
// each block (a material point, a MOL cell) with its own Newton iteration and convergence test,
// as SUNDIALS' example ark_brusselator1D_task_local_nls.cpp does. Used by the point batch
// (src/point/batch.cpp) and the MOL imex integrator (src/rod/mol/cell_newton.cpp). Part of the
// SUNDIALS boundary layer (src/sundials): the owner of the SUNNonlinearSolver it builds.
//
// The system SUNDIALS hands over (StageSystem): z = pred + c and
//     G(c) = c - gamma f(z) - ssign s = 0,
// i.e. z = a + gamma f(z) with a = pred + ssign s: a backward-Euler step of length gamma from a.
// ARKStep: s = sdata, ssign = 1; CVODE: s = zn[1], ssign = -rl1.
#include <sundials/sundials_nonlinearsolver.h>
#include <sundials/sundials_nvector.h>

#include "smawave/sundials/callback.hpp"

namespace smawave {

enum class StageOwner { arkstep, cvode };

struct StageSystem {
  double t = 0.0, gamma = 0.0, ssign = 1.0;
  const double* pred = nullptr;
  const double* s = nullptr;
};
// Reads the stage system from the integrator memory `mem` (the last argument of the solve).
bool stage_system(StageOwner owner, void* mem, StageSystem& out);

// SUNDIALS' Newton convergence test for one block: with del the weighted RMS norm of the
// iteration's update, converged when del min(1, crate) <= tol (crate the estimated rate of
// convergence, at least 0.3 of the previous one), diverged when del > 2 del_previous.
class NewtonTest {
 public:
  enum Result { next, converged, diverged };
  Result operator()(double del, double tol) noexcept {
    if (!(del == del) || del > 1e300) return diverged;
    if (it_ > 0) crate_ = crate_ * 0.3 > del / delp_ ? crate_ * 0.3 : del / delp_;
    const Result r = del * (crate_ < 1.0 ? crate_ : 1.0) <= tol ? converged
                     : (it_ > 0 && del > 2.0 * delp_)            ? diverged
                                                                  : next;
    delp_ = del;
    ++it_;
    return r;
  }
  int iterations() const noexcept { return it_; }

 private:
  int it_ = 0;
  double crate_ = 1.0, delp_ = 0.0;
};

// The solver's side. solve() returns SUN_NLS_SUCCESS, SUN_NLS_CONV_RECVR (the integrator cuts
// the step) or a negative flag; the SUNNonlinearSolver reports last_iters / last_fails to the
// integrator's counters and takes its maximum iteration count from SetMaxNonlinIters.
class TaskLocalSolver {
 public:
  virtual ~TaskLocalSolver() = default;
  virtual int solve(N_Vector zpred, N_Vector zcor, N_Vector w, double tol, void* mem) = 0;
  int max_iters = 3;
  long last_iters = 0, last_fails = 0;
  sundials::CallbackGuard guard;  // an exception thrown by solve(): rethrown after the SUNDIALS call
  void rethrow_if_any() { guard.rethrow_if_any(); }
};

// Owner of the SUNNonlinearSolver (the TaskLocalSolver outlives it and is not owned).
class TaskLocalNls {
 public:
  TaskLocalNls(SUNContext ctx, TaskLocalSolver& solver);
  ~TaskLocalNls();
  TaskLocalNls(const TaskLocalNls&) = delete;
  TaskLocalNls& operator=(const TaskLocalNls&) = delete;
  operator SUNNonlinearSolver() const noexcept { return nls_; }
  SUNNonlinearSolver get() const noexcept { return nls_; }

 private:
  SUNNonlinearSolver nls_ = nullptr;
};

}  // namespace smawave
