// The fixed-size dense direct linear solver (see small_dense_ls.hpp).
#include "smawave/sundials/small_dense_ls.hpp"

#include <sundials/sundials_math.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <cmath>

#include "smawave/sundials/custom_ls.hpp"

namespace smawave::sundials {

namespace {

constexpr int kN = 6;

struct Content {
  sunindextype pivots[kN];
  sunindextype last_flag = 0;
};
Content* content(SUNLinearSolver S) noexcept { return static_cast<Content*>(S->content); }

// The matrices this file serves: SUNDenseMatrix, 6 x 6.
bool is_dense6(SUNMatrix M) noexcept {
  return M && SUNMatGetID(M) == SUNMATRIX_DENSE && SM_ROWS_D(M) == kN && SM_COLUMNS_D(M) == kN;
}

// SUNDlsMat_denseGETRF on column-major a (column k at a + k N): 0, or k + 1 for a zero pivot in
// column k.
sunindextype getrf(double* a, sunindextype* p) noexcept {
  for (int k = 0; k < kN; ++k) {
    double* col_k = a + k * kN;
    int l = k;
    for (int i = k + 1; i < kN; ++i)
      if (std::fabs(col_k[i]) > std::fabs(col_k[l])) l = i;
    p[k] = l;
    if (col_k[l] == 0.0) return k + 1;
    if (l != k)
      for (int i = 0; i < kN; ++i) {
        const double t = a[i * kN + l];
        a[i * kN + l] = a[i * kN + k];
        a[i * kN + k] = t;
      }
    const double mult = 1.0 / col_k[k];
    for (int i = k + 1; i < kN; ++i) col_k[i] *= mult;
    for (int j = k + 1; j < kN; ++j) {
      double* col_j = a + j * kN;
      const double a_kj = col_j[k];
      if (a_kj != 0.0)
        for (int i = k + 1; i < kN; ++i) col_j[i] -= a_kj * col_k[i];
    }
  }
  return 0;
}

// SUNDlsMat_denseGETRS.
void getrs(const double* a, const sunindextype* p, double* b) noexcept {
  for (int k = 0; k < kN; ++k) {
    const auto pk = static_cast<int>(p[k]);
    if (pk != k) {
      const double t = b[k];
      b[k] = b[pk];
      b[pk] = t;
    }
  }
  for (int k = 0; k < kN - 1; ++k) {
    const double* col_k = a + k * kN;
    const double bk = b[k];
    for (int i = k + 1; i < kN; ++i) b[i] -= col_k[i] * bk;
  }
  for (int k = kN - 1; k > 0; --k) {
    const double* col_k = a + k * kN;
    b[k] /= col_k[k];
    const double bk = b[k];
    for (int i = 0; i < k; ++i) b[i] -= col_k[i] * bk;
  }
  b[0] /= a[0];
}

SUNLinearSolver_Type get_type(SUNLinearSolver) { return SUNLINEARSOLVER_DIRECT; }
SUNLinearSolver_ID get_id(SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; }
int initialize(SUNLinearSolver S) {
  content(S)->last_flag = SUNLS_SUCCESS;
  return SUNLS_SUCCESS;
}
int setup(SUNLinearSolver S, SUNMatrix A) {
  if (!S || !A) return SUNLS_MEM_NULL;
  Content* c = content(S);
  double* a = SUNDenseMatrix_Data(A);
  if (!a) {
    c->last_flag = SUNLS_MEM_FAIL;
    return SUNLS_MEM_FAIL;
  }
  c->last_flag = getrf(a, c->pivots);
  return c->last_flag > 0 ? SUNLS_LUFACT_FAIL : SUNLS_SUCCESS;
}
int solve(SUNLinearSolver S, SUNMatrix A, N_Vector x, N_Vector b, realtype) {
  if (!S || !A || !x || !b) return SUNLS_MEM_NULL;
  N_VScale(1.0, b, x);  // as SUNLinSolSolve_Dense
  Content* c = content(S);
  const double* a = SUNDenseMatrix_Data(A);
  double* xd = N_VGetArrayPointer(x);
  if (!a || !xd) {
    c->last_flag = SUNLS_MEM_FAIL;
    return SUNLS_MEM_FAIL;
  }
  getrs(a, c->pivots, xd);
  c->last_flag = SUNLS_SUCCESS;
  return SUNLS_SUCCESS;
}
sunindextype last_flag(SUNLinearSolver S) { return content(S)->last_flag; }
int space(SUNLinearSolver, long* lrw, long* liw) {
  *lrw = 0;
  *liw = 2 + kN;
  return SUNLS_SUCCESS;
}

// The matrix operations the integrators' linear-solver setup calls on the 6 x 6 Newton matrix
// (SUNMatCopy, SUNMatScaleAddI, SUNMatZero; SUNMatClone keeps them on the saved Jacobian), as
// SUNDIALS' dense ones compute them element by element.
int mat_zero(SUNMatrix A) {
  double* a = SM_DATA_D(A);
  for (int i = 0; i < kN * kN; ++i) a[i] = 0.0;
  return SUNMAT_SUCCESS;
}
int mat_copy(SUNMatrix A, SUNMatrix B) {
  if (!is_dense6(B)) return SUNMAT_ILL_INPUT;
  const double* a = SM_DATA_D(A);
  double* b = SM_DATA_D(B);
  for (int i = 0; i < kN * kN; ++i) b[i] = a[i];
  return SUNMAT_SUCCESS;
}
int mat_scale_add_i(realtype c, SUNMatrix A) {
  double* a = SM_DATA_D(A);
  for (int i = 0; i < kN * kN; ++i) a[i] *= c;
  for (int j = 0; j < kN; ++j) a[j * kN + j] += 1.0;
  return SUNMAT_SUCCESS;
}
SUNMatrix mat_clone(SUNMatrix A) {
  SUNMatrix B = SUNDenseMatrix(kN, kN, A->sunctx);
  if (B) use_small_dense_ops(B);
  return B;
}

}  // namespace

void use_small_dense_ops(SUNMatrix A) noexcept {
  if (!is_dense6(A)) return;
  A->ops->zero = mat_zero;
  A->ops->copy = mat_copy;
  A->ops->scaleaddi = mat_scale_add_i;
  A->ops->clone = mat_clone;
}

SUNLinearSolver small_dense_solver(N_Vector y, SUNMatrix A, SUNContext ctx) {
  if (!y || !is_dense6(A) || N_VGetLength(y) != kN) return SUNLinSol_Dense(y, A, ctx);
  SUNLinearSolver S = new_linear_solver<Content>(ctx);
  if (!S) return nullptr;
  S->ops->gettype = get_type;
  S->ops->getid = get_id;
  S->ops->initialize = initialize;
  S->ops->setup = setup;
  S->ops->solve = solve;
  S->ops->lastflag = last_flag;
  S->ops->space = space;
  return S;
}

}  // namespace smawave::sundials
