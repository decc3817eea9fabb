#pragma once
// The cell-local linear solve of the implicit relaxation: the Newton matrix I - gamma J of the
// relaxation part is block diagonal (one nblock x nblock block per cell, from Model1D's analytic
// Jacobian; identity on the velocities, strains and energy scalars). BlockSolver factors the
// blocks of active cells (LU with partial pivoting, nblock <= 6) and solves them in place.
// It is used through the preconditioner hooks (t, y, gamma from the integrator) in two ways:
//  - the fast implicit stepper of mri, and imex under material.rate_source = "local":
//    make_block_linear_solver(), a matrix-free SUNLinearSolver whose solve applies the block
//    solve exactly (one "iteration");
//  - bdf under the local rate source: the block-Jacobi preconditioner of CVODE's SPGMR.
// (imex and bdf under the nominal rate source solve their stages cell by cell: cell_newton.hpp.)
#include <vector>

#include <sundials/sundials_linearsolver.h>

#include "rod_system.hpp"

namespace smawave::mol {

class BlockSolver {
 public:
  explicit BlockSolver(RodSystem& sys) : sys_(sys) {}
  // Evaluate the cell Jacobians at (t, y) and factor I - gamma J. Returns false when a block
  // is singular (the caller reports a recoverable failure).
  bool setup(double t, const double* y, double gamma);
  // Re-factor the stored Jacobians with a new gamma.
  bool refactor(double gamma);
  // x <- (I - gamma J)^-1 x, block by block.
  void solve(double* x) const;
  long setups = 0, factorizations = 0, solves = 0, active_blocks = 0;

 private:
  RodSystem& sys_;
  std::vector<double> J_, LU_;
  std::vector<int> piv_;
  std::vector<unsigned char> active_;
};

// A matrix-free SUNLinearSolver (type ITERATIVE) that calls the preconditioner set on it (setup = psetup,
// solve = psolve): with the block solver as preconditioner, it is an exact block-diagonal solve.
SUNLinearSolver make_block_linear_solver(SUNContext ctx);

}  // namespace smawave::mol
