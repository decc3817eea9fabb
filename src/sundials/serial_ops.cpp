// Compiled serial N_Vector operations (see serial_ops.hpp).
#include "smawave/sundials/serial_ops.hpp"

#include <nvector/nvector_serial.h>

#include <algorithm>
#include <cmath>

namespace smawave::sundials {

namespace {

using Real = realtype;
using Index = sunindextype;

// The element-wise operations also in an AVX2 clone, chosen at load time where the CPU has it
// (GCC's function multiversioning). Each element is computed by the same operations in the same
// order (AVX2 without FMA; no reduction is cloned), so the results are the same bit for bit.
#if defined(__GNUC__) && defined(__x86_64__) && !defined(__clang__)
#define SMAWAVE_SIMD_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define SMAWAVE_SIMD_CLONES
#endif

inline Index len(N_Vector v) noexcept { return NV_LENGTH_S(v); }
inline Real* data(N_Vector v) noexcept { return NV_DATA_S(v); }

// y += a x (a = 1 and a = -1 as SUNDIALS writes them: exact either way)
SMAWAVE_SIMD_CLONES void axpy(Real a, N_Vector x, N_Vector y) noexcept {
  const Real* xd = data(x);
  Real* yd = data(y);
  const Index n = len(x);
  if (a == 1.0) {
    for (Index i = 0; i < n; ++i) yd[i] += xd[i];
  } else if (a == -1.0) {
    for (Index i = 0; i < n; ++i) yd[i] -= xd[i];
  } else {
    for (Index i = 0; i < n; ++i) yd[i] += a * xd[i];
  }
}

// z = a x + b y with SUNDIALS' case analysis (the same rounding in every case).
SMAWAVE_SIMD_CLONES void linear_sum(Real a, N_Vector x, Real b, N_Vector y, N_Vector z) noexcept {
  if (b == 1.0 && z == y) return axpy(a, x, y);
  if (a == 1.0 && z == x) return axpy(b, y, x);
  const Real* xd = data(x);
  const Real* yd = data(y);
  Real* zd = data(z);
  const Index n = len(x);
  if (a == 1.0 && b == 1.0) {
    for (Index i = 0; i < n; ++i) zd[i] = xd[i] + yd[i];
  } else if (a == 1.0 && b == -1.0) {
    for (Index i = 0; i < n; ++i) zd[i] = xd[i] - yd[i];
  } else if (a == -1.0 && b == 1.0) {
    for (Index i = 0; i < n; ++i) zd[i] = yd[i] - xd[i];
  } else if (a == 1.0) {
    for (Index i = 0; i < n; ++i) zd[i] = b * yd[i] + xd[i];
  } else if (b == 1.0) {
    for (Index i = 0; i < n; ++i) zd[i] = a * xd[i] + yd[i];
  } else if (a == -1.0) {
    for (Index i = 0; i < n; ++i) zd[i] = b * yd[i] - xd[i];
  } else if (b == -1.0) {
    for (Index i = 0; i < n; ++i) zd[i] = a * xd[i] - yd[i];
  } else if (a == b) {
    for (Index i = 0; i < n; ++i) zd[i] = a * (xd[i] + yd[i]);
  } else if (a == -b) {
    for (Index i = 0; i < n; ++i) zd[i] = a * (xd[i] - yd[i]);
  } else {
    for (Index i = 0; i < n; ++i) zd[i] = a * xd[i] + b * yd[i];
  }
}

// z = a x + b y, the one formula for every a and b (the MOL rod's historical form: it rounds
// differently from SUNDIALS' only where a = +-b, a != +-1).
SMAWAVE_SIMD_CLONES void linear_sum_plain(Real a, N_Vector x, Real b, N_Vector y, N_Vector z) noexcept {
  const Real* xd = data(x);
  const Real* yd = data(y);
  Real* zd = data(z);
  for (Index i = 0, n = len(x); i < n; ++i) zd[i] = a * xd[i] + b * yd[i];
}

SMAWAVE_SIMD_CLONES void scale(Real c, N_Vector x, N_Vector z) noexcept {
  const Index n = len(x);
  Real* zd = data(z);
  const Real* xd = data(x);
  if (z == x) {
    for (Index i = 0; i < n; ++i) zd[i] *= c;
  } else if (c == 1.0) {
    for (Index i = 0; i < n; ++i) zd[i] = xd[i];
  } else if (c == -1.0) {
    for (Index i = 0; i < n; ++i) zd[i] = -xd[i];
  } else {
    for (Index i = 0; i < n; ++i) zd[i] = c * xd[i];
  }
}

SMAWAVE_SIMD_CLONES void constant(Real c, N_Vector z) noexcept {
  Real* zd = data(z);
  for (Index i = 0, n = len(z); i < n; ++i) zd[i] = c;
}

SMAWAVE_SIMD_CLONES void absolute(N_Vector x, N_Vector z) noexcept {
  const Real* xd = data(x);
  Real* zd = data(z);
  for (Index i = 0, n = len(x); i < n; ++i) zd[i] = xd[i] < 0.0 ? -xd[i] : xd[i];
}

SMAWAVE_SIMD_CLONES void inverse(N_Vector x, N_Vector z) noexcept {
  const Real* xd = data(x);
  Real* zd = data(z);
  for (Index i = 0, n = len(x); i < n; ++i) zd[i] = 1.0 / xd[i];
}

Real minimum(N_Vector x) noexcept {
  const Real* xd = data(x);
  Real m = xd[0];
  for (Index i = 1, n = len(x); i < n; ++i)
    if (xd[i] < m) m = xd[i];
  return m;
}

// z = sum_k c[k] X[k] in SUNDIALS' fallback order (N_VLinearCombination without a fused
// operation: z = c0 X0, z = z + c1 X1, ..., as N_VScale and N_VLinearSum(c, X, 1, z, z) compute
// them); the vectors after the first two four at a time, one pass over z per four vectors, the
// additions in the same order, so bit-identical. z may be X[0].
SMAWAVE_SIMD_CLONES int linear_combination(int nv, Real* c, N_Vector* X, N_Vector z) noexcept {
  if (nv < 1) return -1;
  if (nv == 1) {
    scale(c[0], X[0], z);
    return 0;
  }
  Real* zd = data(z);
  const Index n = len(z);
  {
    const Real* x0 = data(X[0]);
    const Real* x1 = data(X[1]);
    const Real c0 = c[0], c1 = c[1];
    for (Index i = 0; i < n; ++i) zd[i] = c0 * x0[i] + c1 * x1[i];
  }
  int k = 2;
  for (; k + 4 <= nv; k += 4) {
    const Real* x0 = data(X[k]);
    const Real* x1 = data(X[k + 1]);
    const Real* x2 = data(X[k + 2]);
    const Real* x3 = data(X[k + 3]);
    const Real c0 = c[k], c1 = c[k + 1], c2 = c[k + 2], c3 = c[k + 3];
    for (Index i = 0; i < n; ++i) zd[i] = (((zd[i] + c0 * x0[i]) + c1 * x1[i]) + c2 * x2[i]) + c3 * x3[i];
  }
  for (; k < nv; ++k) {
    const Real* xk = data(X[k]);
    const Real ck = c[k];
    for (Index i = 0; i < n; ++i) zd[i] = zd[i] + ck * xk[i];
  }
  return 0;
}

SMAWAVE_SIMD_CLONES void prod(N_Vector x, N_Vector y, N_Vector z) noexcept {
  const Real* xd = data(x);
  const Real* yd = data(y);
  Real* zd = data(z);
  for (Index i = 0, n = len(x); i < n; ++i) zd[i] = xd[i] * yd[i];
}

SMAWAVE_SIMD_CLONES void divide(N_Vector x, N_Vector y, N_Vector z) noexcept {
  const Real* xd = data(x);
  const Real* yd = data(y);
  Real* zd = data(z);
  for (Index i = 0, n = len(x); i < n; ++i) zd[i] = xd[i] / yd[i];
}

SMAWAVE_SIMD_CLONES void add_const(N_Vector x, Real b, N_Vector z) noexcept {
  const Real* xd = data(x);
  Real* zd = data(z);
  for (Index i = 0, n = len(x); i < n; ++i) zd[i] = xd[i] + b;
}

Real dot(N_Vector x, N_Vector y) noexcept {
  const Real* xd = data(x);
  const Real* yd = data(y);
  Real s = 0.0;
  for (Index i = 0, n = len(x); i < n; ++i) s += xd[i] * yd[i];
  return s;
}

Real max_norm(N_Vector x) noexcept {
  const Real* xd = data(x);
  Real m = 0.0;
  for (Index i = 0, n = len(x); i < n; ++i) m = std::max(m, std::abs(xd[i]));
  return m;
}

Real wsqrsum(N_Vector x, N_Vector w) noexcept {
  const Real* xd = data(x);
  const Real* wd = data(w);
  Real s = 0.0;
  for (Index i = 0, n = len(x); i < n; ++i) {
    const Real p = xd[i] * wd[i];
    s += p * p;
  }
  return s;
}

Real wrms_norm(N_Vector x, N_Vector w) noexcept { return std::sqrt(wsqrsum(x, w) / static_cast<Real>(len(x))); }

SMAWAVE_SIMD_CLONES void compare(Real c, N_Vector x, N_Vector z) noexcept {
  const Real* xd = data(x);
  Real* zd = data(z);
  for (Index i = 0, n = len(x); i < n; ++i) zd[i] = std::abs(xd[i]) >= c ? 1.0 : 0.0;
}

// Z_i = a_i x + Y_i (the generic fallback too)
int scale_add_multi(int nvec, Real* a, N_Vector x, N_Vector* Y, N_Vector* Z) noexcept {
  for (int k = 0; k < nvec; ++k) linear_sum(a[k], x, 1.0, Y[k], Z[k]);
  return 0;
}

}  // namespace

void use_compiled_serial_ops(N_Vector v, LinearSum form) noexcept {
  if (!v || N_VGetVectorID(v) != SUNDIALS_NVEC_SERIAL) return;
  N_Vector_Ops o = v->ops;
  o->nvlinearsum = form == LinearSum::sundials ? linear_sum : linear_sum_plain;
  o->nvscale = scale;
  o->nvconst = constant;
  o->nvabs = absolute;
  o->nvinv = inverse;
  o->nvmin = minimum;
  o->nvlinearcombination = linear_combination;
  o->nvscaleaddmulti = scale_add_multi;
  o->nvprod = prod;
  o->nvdiv = divide;
  o->nvaddconst = add_const;
  o->nvdotprod = dot;
  o->nvdotprodlocal = dot;
  o->nvmaxnorm = max_norm;
  o->nvmaxnormlocal = max_norm;
  o->nvwrmsnorm = wrms_norm;
  o->nvwsqrsumlocal = wsqrsum;
  o->nvcompare = compare;
}

}  // namespace smawave::sundials
