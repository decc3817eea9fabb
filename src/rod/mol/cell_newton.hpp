#pragma once
// The implicit stage of the MOL imex integrator solved cell by cell (a task-local nonlinear
// solver, task_local_nls.hpp). Under the nominal rate source the relaxation part of the rod is
// block diagonal: the stage equation of cell i is
//     z_i = a_i + gamma f_i(z_i),   a = pred + ssign s,
// a backward-Euler step of length gamma of the cell's constitutive relaxation at fixed total
// strain, from the state a_i. That is the step the point layer's return map solves (its
// equations are the backward-Euler equations of the same rates), so every inelastic cell
//   1. starts from the return map of that cell (eps_dot = 0 over gamma from a_i); a cell elastic at
//      a_i has f = 0 and z_i = a_i exactly, with no Newton iteration;
//   2. polishes it with Newton's method on the exact residual r = z - a - gamma f(z) with the
//      analytic block Jacobian (I - gamma J_i), a backtracking line search on |r| (halving, at most
//      4 times) and its own convergence test (SUNDIALS': NewtonTest); if the return map fails the
//      Newton iteration starts from a_i. (A return map that ends saturated, |eps_tr| = eps_m, where
//      the rates jump to 0 and the smooth residual may have no root, is not taken as the step:
//      its increment over gamma is no rate of the model, and ARKODE's error test then failed
//      repeatedly on cases/stiff_transformation.toml; the step is cut instead.)
// The velocities, strains and W have no relaxation (z = a); the dissipated and hypoelastic
// energies follow from one evaluation of the relaxation at the converged z. A cell that does not
// converge makes the solve return a recoverable failure (the integrator cuts the step); the last
// failure's diagnosis (cell, time, cause) is kept for the error message.
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "rod_system.hpp"
#include "smawave/point/integrator.hpp"
#include "smawave/point/stage_newton.hpp"
#include "smawave/sundials/task_local_nls.hpp"

namespace smawave::mol {

class CellNewton final : public TaskLocalSolver {
 public:
  // owner: ARKStep (imex: the implicit part is the relaxation alone) or CVODE (bdf: the whole
  // right-hand side, see solve()). The scene must have the nominal rate source (applies()).
  CellNewton(RodSystem& sys, StageOwner owner);
  static bool applies(const RodSystem& sys);
  int solve(N_Vector zpred, N_Vector zcor, N_Vector w, double tol, void* mem) override;
  void stats(std::map<std::string, double>& s) const;
  const std::string& last_failure() const noexcept { return failure_; }

 private:

  RodSystem& sys_;
  StageOwner owner_;
  StageNewton stage_;  // the per-cell solve
  bool relax_cells(double t, const double* b, double* z, const double* w, double gamma, double tol);
  void finish(double t, const double* b, double gamma);
  std::vector<double> a_, b_, z_, zk_, f_, fr_;
  long solves_ = 0, cells_ = 0, outer_ = 0, outer_fails_ = 0;
  std::string failure_;
};

}  // namespace smawave::mol
