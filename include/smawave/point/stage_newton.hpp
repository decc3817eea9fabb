#pragma once
// One material point's implicit stage, globalised as a return map is:
//     z = a + gamma f(z, eps_dot)
// (f = Model1D::rates) is a backward-Euler step of length gamma from the state a at the strain
// rate eps_dot: the step the return map solves (its equations are the backward-Euler equations
// of the same rates). StageNewton therefore
//   1. starts from the return map of the point (eps_dot over gamma from a); if it throws, from a;
//   2. polishes that start with Newton on the exact residual r = z - a - gamma f(z) with the
//      analytic Jacobian (I - gamma J, core/small_lu.hpp), a backtracking line search on the
//      weighted residual (halving, at most 4 times), and SUNDIALS' convergence test on the
//      update (NewtonTest, task_local_nls.hpp) in the weights w of the integrator.
// The unknowns are n components of State1D (comp[k] is the State1D index of unknown k; the MOL
// carries only the active flows' variables, a point all six); the other components keep a's.
// Used by the MOL cell Newton (src/rod/mol/cell_newton.cpp). Not thread-safe: one per thread.
// (Tried as the stage solver of arkode-dirk and cvode-bdf too and not kept: cvode-bdf then
// stopped with CV_ERR_FAILURE at t = 0 on test_point's stiff cases until its error-test failures
// were raised to 20, and test_driver's unloading case ended with eps_tr at eps_m instead of
// 8e-9 below it; docs/perf/mol.md.)
#include <memory>
#include <string>

#include "smawave/point/integrator.hpp"

namespace smawave {

class StageNewton {
 public:
  StageNewton(const Model1D& model, const PointIntegratorOptions& opts);
  ~StageNewton();
  // z <- the solution from a; w: the n weights; false (with why()) when Newton does not converge.
  bool solve(const State1D& a, double eps_dot, double gamma, int n, const int* comp, const double* w,
             double tol, int max_iters, State1D& z);
  const std::string& why() const noexcept { return why_; }
  long iters = 0, damped = 0, rm_fails = 0, fails = 0;

 private:
  double residual(const double* x, const double* a, State1D& st, double eps_dot, double gamma, int n,
                  const int* comp, const double* w, double* r) const;
  const Model1D& model_;
  std::unique_ptr<PointIntegrator> rm_;
  std::string why_, rm_what_;
};

}  // namespace smawave
