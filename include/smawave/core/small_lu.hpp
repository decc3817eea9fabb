#pragma once
// Dense LU with partial pivoting of one small row-major block (n <= 6: a material point's
// 6 x 6 Newton matrix, or a MOL cell's constitutive block), in place. The one implementation
// behind the point batch (src/point/batch.cpp), the MOL block solver and the MOL cell Newton
// (src/rod/mol/).
//
//   lu_factor<N>(A, perm, n)  P A = L U; L's multipliers below the diagonal, U above it with its
//                             diagonal stored inverted; perm is the row permutation,
//                             (P b)_i = b[perm[i]]. False if a pivot is zero or not finite.
//   lu_solve<N>(A, perm, x, n) x <- A^-1 x.
// N > 0 fixes the size at compile time (the loops unroll and x stays in registers: a loop over a
// stack array stalled on store forwarding in the batched Newton); N = 0 takes the run-time n.
#include <cmath>
#include <utility>

namespace smawave::linalg {

template <int N = 0>
bool lu_factor(double* A, int* perm, int n = N) noexcept {
  if constexpr (N > 0) n = N;
  int piv[8];
  if (n < 1 || n > 8) return false;
  for (int k = 0; k < n; ++k) {
    int p = k;
    double best = std::abs(A[k * n + k]);
    for (int i = k + 1; i < n; ++i)
      if (std::abs(A[i * n + k]) > best) { best = std::abs(A[i * n + k]); p = i; }
    if (!(best > 0.0) || !std::isfinite(best)) return false;
    piv[k] = p;
    if (p != k)
      for (int j = 0; j < n; ++j) std::swap(A[k * n + j], A[p * n + j]);
    const double inv = 1.0 / A[k * n + k];
    A[k * n + k] = inv;
    for (int i = k + 1; i < n; ++i) {
      const double l = A[i * n + k] * inv;
      A[i * n + k] = l;
      if (l != 0.0)
        for (int j = k + 1; j < n; ++j) A[i * n + j] -= l * A[k * n + j];
    }
  }
  // The factorisation swapped whole rows (multipliers included) in the order k = 0..n-1.
  for (int i = 0; i < n; ++i) perm[i] = i;
  for (int k = 0; k < n; ++k) std::swap(perm[k], perm[piv[k]]);
  return true;
}

template <int N = 0>
void lu_solve(const double* A, const int* perm, double* xv, int n = N) noexcept {
  if constexpr (N > 0) {
    double x[N];
#pragma GCC unroll 8
    for (int i = 0; i < N; ++i) x[i] = xv[perm[i]];
#pragma GCC unroll 8
    for (int k = 0; k < N; ++k)
#pragma GCC unroll 8
      for (int i = k + 1; i < N; ++i) x[i] -= A[i * N + k] * x[k];
#pragma GCC unroll 8
    for (int k = N - 1; k >= 0; --k) {
      double s = x[k];
#pragma GCC unroll 8
      for (int j = k + 1; j < N; ++j) s -= A[k * N + j] * x[j];
      x[k] = s * A[k * N + k];  // the diagonal holds 1 / U_kk
    }
#pragma GCC unroll 8
    for (int i = 0; i < N; ++i) xv[i] = x[i];
  } else {
    double x[8];
    for (int i = 0; i < n; ++i) x[i] = xv[perm[i]];
    for (int k = 0; k < n; ++k)
      for (int i = k + 1; i < n; ++i) x[i] -= A[i * n + k] * x[k];
    for (int k = n - 1; k >= 0; --k) {
      double s = x[k];
      for (int j = k + 1; j < n; ++j) s -= A[k * n + j] * x[j];
      x[k] = s * A[k * n + k];
    }
    for (int i = 0; i < n; ++i) xv[i] = x[i];
  }
}

}  // namespace smawave::linalg
