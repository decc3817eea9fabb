#pragma once
// The globalised stage solver of the per-point arkode-dirk and cvode-bdf (private to the point
// layer), the rescue of a call whose SUNDIALS Newton failed: the implicit stage z = pred + c,
// z = a + gamma f(z) (ARKStep: a = pred + s; CVODE: a = pred - rl1 zn[1]) solved by StageNewton
// (smawave/point/stage_newton.hpp: the return map's solution as the initial iterate, Newton with
// a backtracking line search), as one task-local block. SUNDIALS' Newton starts from the
// predictor and, where a flow switches on at a stiff setting, fails at every step it tries
// (docs/performance.md, the stability maps).
#include <memory>

#include "smawave/point/stage_newton.hpp"
#include "smawave/sundials/task_local_nls.hpp"

namespace smawave::detail {

class StageNls final : private TaskLocalSolver {
 public:
  // eps_dot: the strain rate of the current call (read at every solve).
  StageNls(SUNContext ctx, StageOwner owner, const Model1D& m, const PointIntegratorOptions& o,
           const double& eps_dot);
  SUNNonlinearSolver get() const noexcept { return nls_.get(); }
  using TaskLocalSolver::rethrow_if_any;

 private:
  int solve(N_Vector zpred, N_Vector zcor, N_Vector w, double tol, void* mem) override;
  StageOwner owner_;
  StageNewton stage_;
  const double& eps_dot_;
  int iters_;
  TaskLocalNls nls_;
};

}  // namespace smawave::detail
