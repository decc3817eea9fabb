// Serial N_Vector operations compiled with the project's flags: see fast_nvector.hpp.
#include "fast_nvector.hpp"

#include <algorithm>
#include <cmath>

namespace smawave::mol {

namespace {

inline double* dat(N_Vector v) noexcept { return NV_DATA_S(v); }
inline sunindextype len(N_Vector v) noexcept { return NV_LENGTH_S(v); }

void linear_sum(realtype a, N_Vector x, realtype b, N_Vector y, N_Vector z) {
  const double* xd = dat(x);
  const double* yd = dat(y);
  double* zd = dat(z);
  const sunindextype n = len(x);
  for (sunindextype i = 0; i < n; ++i) zd[i] = a * xd[i] + b * yd[i];
}

void const_(realtype c, N_Vector z) {
  double* zd = dat(z);
  std::fill(zd, zd + len(z), c);
}

void prod(N_Vector x, N_Vector y, N_Vector z) {
  const double* xd = dat(x);
  const double* yd = dat(y);
  double* zd = dat(z);
  const sunindextype n = len(x);
  for (sunindextype i = 0; i < n; ++i) zd[i] = xd[i] * yd[i];
}

void div(N_Vector x, N_Vector y, N_Vector z) {
  const double* xd = dat(x);
  const double* yd = dat(y);
  double* zd = dat(z);
  const sunindextype n = len(x);
  for (sunindextype i = 0; i < n; ++i) zd[i] = xd[i] / yd[i];
}

void scale(realtype c, N_Vector x, N_Vector z) {
  const double* xd = dat(x);
  double* zd = dat(z);
  const sunindextype n = len(x);
  for (sunindextype i = 0; i < n; ++i) zd[i] = c * xd[i];
}

void abs_(N_Vector x, N_Vector z) {
  const double* xd = dat(x);
  double* zd = dat(z);
  const sunindextype n = len(x);
  for (sunindextype i = 0; i < n; ++i) zd[i] = std::abs(xd[i]);
}

void inv(N_Vector x, N_Vector z) {
  const double* xd = dat(x);
  double* zd = dat(z);
  const sunindextype n = len(x);
  for (sunindextype i = 0; i < n; ++i) zd[i] = 1.0 / xd[i];
}

void add_const(N_Vector x, realtype b, N_Vector z) {
  const double* xd = dat(x);
  double* zd = dat(z);
  const sunindextype n = len(x);
  for (sunindextype i = 0; i < n; ++i) zd[i] = xd[i] + b;
}

realtype dot(N_Vector x, N_Vector y) {
  const double* xd = dat(x);
  const double* yd = dat(y);
  const sunindextype n = len(x);
  double s = 0.0;
  for (sunindextype i = 0; i < n; ++i) s += xd[i] * yd[i];
  return s;
}

realtype max_norm(N_Vector x) {
  const double* xd = dat(x);
  const sunindextype n = len(x);
  double m = 0.0;
  for (sunindextype i = 0; i < n; ++i) m = std::max(m, std::abs(xd[i]));
  return m;
}

realtype wsqrsum(N_Vector x, N_Vector w) {
  const double* xd = dat(x);
  const double* wd = dat(w);
  const sunindextype n = len(x);
  double s = 0.0;
  for (sunindextype i = 0; i < n; ++i) {
    const double p = xd[i] * wd[i];
    s += p * p;
  }
  return s;
}

realtype wrms_norm(N_Vector x, N_Vector w) {
  return std::sqrt(wsqrsum(x, w) / static_cast<double>(len(x)));
}

void compare(realtype c, N_Vector x, N_Vector z) {
  const double* xd = dat(x);
  double* zd = dat(z);
  const sunindextype n = len(x);
  for (sunindextype i = 0; i < n; ++i) zd[i] = std::abs(xd[i]) >= c ? 1.0 : 0.0;
}

// z = sum_k c[k] X[k], summed left to right (as SUNDIALS' fallback: z = c0 X0 + c1 X1, then
// z = z + c_k X_k). z may be X[0].
int linear_combination(int nv, realtype* c, N_Vector* X, N_Vector z) {
  if (nv < 1) return -1;
  double* zd = dat(z);
  const sunindextype n = len(z);
  if (nv == 1) {
    const double* x0 = dat(X[0]);
    for (sunindextype i = 0; i < n; ++i) zd[i] = c[0] * x0[i];
    return 0;
  }
  {
    const double* x0 = dat(X[0]);
    const double* x1 = dat(X[1]);
    const double c0 = c[0], c1 = c[1];
    for (sunindextype i = 0; i < n; ++i) zd[i] = c0 * x0[i] + c1 * x1[i];
  }
  // The remaining vectors four at a time: one pass over z per four vectors instead of one per
  // vector, the additions in the same order (z + c2 X2) + c3 X3 + ..., so bit-identical.
  int k = 2;
  for (; k + 4 <= nv; k += 4) {
    const double* x0 = dat(X[k]);
    const double* x1 = dat(X[k + 1]);
    const double* x2 = dat(X[k + 2]);
    const double* x3 = dat(X[k + 3]);
    const double c0 = c[k], c1 = c[k + 1], c2 = c[k + 2], c3 = c[k + 3];
    for (sunindextype i = 0; i < n; ++i)
      zd[i] = (((zd[i] + c0 * x0[i]) + c1 * x1[i]) + c2 * x2[i]) + c3 * x3[i];
  }
  if (k + 2 <= nv) {
    const double* x0 = dat(X[k]);
    const double* x1 = dat(X[k + 1]);
    const double c0 = c[k], c1 = c[k + 1];
    for (sunindextype i = 0; i < n; ++i) zd[i] = (zd[i] + c0 * x0[i]) + c1 * x1[i];
    k += 2;
  }
  if (k < nv) {
    const double* xk = dat(X[k]);
    const double ck = c[k];
    for (sunindextype i = 0; i < n; ++i) zd[i] = zd[i] + ck * xk[i];
  }
  return 0;
}

// Z[j] = a[j] x + Y[j]; Z[j] may be Y[j].
int scale_add_multi(int nv, realtype* a, N_Vector x, N_Vector* Y, N_Vector* Z) {
  const double* xd = dat(x);
  const sunindextype n = len(x);
  for (int j = 0; j < nv; ++j) {
    const double* yd = dat(Y[j]);
    double* zd = dat(Z[j]);
    const double aj = a[j];
    for (sunindextype i = 0; i < n; ++i) zd[i] = aj * xd[i] + yd[i];
  }
  return 0;
}

}  // namespace

void use_fast_ops(N_Vector v) noexcept {
  if (!v || N_VGetVectorID(v) != SUNDIALS_NVEC_SERIAL) return;
  N_Vector_Ops o = v->ops;
  o->nvlinearsum = linear_sum;
  o->nvconst = const_;
  o->nvprod = prod;
  o->nvdiv = div;
  o->nvscale = scale;
  o->nvabs = abs_;
  o->nvinv = inv;
  o->nvaddconst = add_const;
  o->nvdotprod = dot;
  o->nvdotprodlocal = dot;
  o->nvmaxnorm = max_norm;
  o->nvmaxnormlocal = max_norm;
  o->nvwrmsnorm = wrms_norm;
  o->nvwsqrsumlocal = wsqrsum;
  o->nvcompare = compare;
  o->nvlinearcombination = linear_combination;
  o->nvscaleaddmulti = scale_add_multi;
}

}  // namespace smawave::mol
