// Compiled serial N_Vector operations (see serial_ops.hpp).
#include "smawave/sundials/serial_ops.hpp"

#include <nvector/nvector_serial.h>

namespace smawave::sundials {

namespace {

using Real = realtype;
using Index = sunindextype;

inline Index len(N_Vector v) noexcept { return NV_LENGTH_S(v); }
inline Real* data(N_Vector v) noexcept { return NV_DATA_S(v); }

// y += a x (a = 1 and a = -1 as SUNDIALS writes them: exact either way)
void axpy(Real a, N_Vector x, N_Vector y) noexcept {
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
void linear_sum(Real a, N_Vector x, Real b, N_Vector y, N_Vector z) noexcept {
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

void scale(Real c, N_Vector x, N_Vector z) noexcept {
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

void constant(Real c, N_Vector z) noexcept {
  Real* zd = data(z);
  for (Index i = 0, n = len(z); i < n; ++i) zd[i] = c;
}

void absolute(N_Vector x, N_Vector z) noexcept {
  const Real* xd = data(x);
  Real* zd = data(z);
  for (Index i = 0, n = len(x); i < n; ++i) zd[i] = xd[i] < 0.0 ? -xd[i] : xd[i];
}

void inverse(N_Vector x, N_Vector z) noexcept {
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

// z = sum c_i X_i: SUNDIALS' generic fallback (N_VLinearCombination without a fused operation):
// scale by c_0, then add c_i X_i one by one.
int linear_combination(int nvec, Real* c, N_Vector* X, N_Vector z) noexcept {
  scale(c[0], X[0], z);
  for (int k = 1; k < nvec; ++k) linear_sum(c[k], X[k], 1.0, z, z);
  return 0;
}

// Z_i = a_i x + Y_i (the generic fallback too)
int scale_add_multi(int nvec, Real* a, N_Vector x, N_Vector* Y, N_Vector* Z) noexcept {
  for (int k = 0; k < nvec; ++k) linear_sum(a[k], x, 1.0, Y[k], Z[k]);
  return 0;
}

}  // namespace

void use_compiled_serial_ops(N_Vector v) noexcept {
  N_Vector_Ops o = v->ops;
  o->nvlinearsum = linear_sum;
  o->nvscale = scale;
  o->nvconst = constant;
  o->nvabs = absolute;
  o->nvinv = inverse;
  o->nvmin = minimum;
  o->nvlinearcombination = linear_combination;
  o->nvscaleaddmulti = scale_add_multi;
}

}  // namespace smawave::sundials
