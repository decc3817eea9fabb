#include "block_solver.hpp"

#include <sundials/sundials_iterative.h>
#include <nvector/nvector_serial.h>

#include <cmath>

#include "smawave/core/small_lu.hpp"
#include "smawave/sundials/custom_ls.hpp"

namespace smawave::mol {

namespace {

template <int NB>
void solve_blocks(const double* LU, const int* piv, const unsigned char* active, int N, int nb,
                  int m, double* x) noexcept {
  const std::size_t b2 = static_cast<std::size_t>(nb) * nb;
  for (int i = 0; i < N; ++i) {
    if (!active[i]) continue;
    linalg::lu_solve<NB>(LU + static_cast<std::size_t>(i) * b2, piv + static_cast<std::size_t>(i) * nb,
                         x + static_cast<std::size_t>(i) * m, nb);
  }
}

}  // namespace

bool BlockSolver::setup(double t, const double* y, double gamma) {
  sys_.relax_jacobian(t, y, J_, active_);
  ++setups;
  return refactor(gamma);
}

bool BlockSolver::refactor(double gamma) {
  const auto& lay = sys_.layout();
  const int nb = lay.nblock, N = lay.cells;
  LU_.resize(J_.size());
  piv_.resize(static_cast<std::size_t>(N) * nb);
  ++factorizations;
  active_blocks = 0;
  bool ok = true;
  for (int i = 0; i < N; ++i) {
    if (!active_[i]) continue;
    ++active_blocks;
    const std::size_t o = static_cast<std::size_t>(i) * nb * nb;
    for (int r = 0; r < nb; ++r)
      for (int c = 0; c < nb; ++c)
        LU_[o + r * nb + c] = (r == c ? 1.0 : 0.0) - gamma * J_[o + r * nb + c];
    ok = linalg::lu_factor(LU_.data() + o, piv_.data() + static_cast<std::size_t>(i) * nb, nb) && ok;
  }
  return ok;
}

void BlockSolver::solve(double* x) const {
  const auto& lay = sys_.layout();
  const int nb = lay.nblock, N = lay.cells, m = lay.per_cell;
  if (active_.size() != static_cast<std::size_t>(N)) return;  // no setup yet: identity
  const double* LU = LU_.data();
  const int* piv = piv_.data();
  const unsigned char* act = active_.data();
  switch (nb) {
    case 1: solve_blocks<1>(LU, piv, act, N, nb, m, x); break;
    case 3: solve_blocks<3>(LU, piv, act, N, nb, m, x); break;
    case 4: solve_blocks<4>(LU, piv, act, N, nb, m, x); break;
    case 6: solve_blocks<6>(LU, piv, act, N, nb, m, x); break;
    default: solve_blocks<0>(LU, piv, act, N, nb, m, x); break;
  }
}

// ---------------------------------------------------------------------------------------------
// SUNLinearSolver (matrix embedded) that applies the block solve exactly. ARKODE 6.4 disables
// lsetup for a matrix-free solver without a preconditioner setup, so the block factorisation is
// registered as the "preconditioner" (ARKStepSetPreconditioner: ARKODE then hands it t, y and
// gamma) and this solver's setup and solve call it: x = P^-1 b with P = I - gamma J exactly.
namespace {

struct Content {
  void* P_data = nullptr;
  SUNPSetupFn pset = nullptr;
  SUNPSolveFn psol = nullptr;
  int last_flag = 0;
};

Content* content(SUNLinearSolver S) { return static_cast<Content*>(S->content); }

// Declared ITERATIVE (matrix-free): ARKODE 6.4 never calls lsetup for a MATRIX_EMBEDDED solver.
// It "converges" in one iteration because the block solve is exact.
SUNLinearSolver_Type ls_type(SUNLinearSolver) { return SUNLINEARSOLVER_ITERATIVE; }
int ls_setatimes(SUNLinearSolver, void*, SUNATimesFn) { return SUNLS_SUCCESS; }  // not needed
realtype ls_resnorm(SUNLinearSolver) { return 0.0; }
SUNLinearSolver_ID ls_id(SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; }
int ls_initialize(SUNLinearSolver) { return SUNLS_SUCCESS; }

int ls_setpreconditioner(SUNLinearSolver S, void* P_data, SUNPSetupFn pset, SUNPSolveFn psol) {
  Content* c = content(S);
  c->P_data = P_data;
  c->pset = pset;
  c->psol = psol;
  return SUNLS_SUCCESS;
}

int ls_setup(SUNLinearSolver S, SUNMatrix) {
  Content* c = content(S);
  if (!c->pset) return c->last_flag = SUNLS_MEM_NULL;
  const int r = c->pset(c->P_data);
  c->last_flag = r == 0 ? SUNLS_SUCCESS : (r > 0 ? SUNLS_PSET_FAIL_REC : SUNLS_PSET_FAIL_UNREC);
  return c->last_flag;
}

int ls_solve(SUNLinearSolver S, SUNMatrix, N_Vector x, N_Vector b, realtype tol) {
  Content* c = content(S);
  if (!c->psol) return c->last_flag = SUNLS_MEM_NULL;
  const int r = c->psol(c->P_data, b, x, tol, SUN_PREC_LEFT);
  c->last_flag = r == 0 ? SUNLS_SUCCESS : (r > 0 ? SUNLS_PSOLVE_FAIL_REC : SUNLS_PSOLVE_FAIL_UNREC);
  return c->last_flag;
}

int ls_numiters(SUNLinearSolver) { return 1; }  // one direct block sweep per solve
sunindextype ls_lastflag(SUNLinearSolver S) { return content(S)->last_flag; }

}  // namespace

SUNLinearSolver make_block_linear_solver(SUNContext ctx) {
  SUNLinearSolver S = sundials::new_linear_solver<Content>(ctx);
  if (!S) return nullptr;
  S->ops->gettype = ls_type;
  S->ops->getid = ls_id;
  S->ops->initialize = ls_initialize;
  S->ops->setatimes = ls_setatimes;
  S->ops->resnorm = ls_resnorm;
  S->ops->setpreconditioner = ls_setpreconditioner;
  S->ops->setup = ls_setup;
  S->ops->solve = ls_solve;
  S->ops->numiters = ls_numiters;
  S->ops->lastflag = ls_lastflag;
  return S;
}

}  // namespace smawave::mol
