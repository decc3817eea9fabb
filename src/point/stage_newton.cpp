// A point's implicit stage from its return map, polished by Newton (see stage_newton.hpp).
#include "smawave/point/stage_newton.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include <fmt/format.h>

#include "smawave/core/error.hpp"
#include "smawave/core/small_lu.hpp"
#include "smawave/sundials/task_local_nls.hpp"

namespace smawave {

namespace {
constexpr int kN = State1D::size;
constexpr int kLineSearchHalvings = 4;

double wrms(const double* x, const double* w, int n) noexcept {
  double s = 0.0;
  for (int k = 0; k < n; ++k) s += (x[k] * w[k]) * (x[k] * w[k]);
  return std::sqrt(s / n);
}
}  // namespace

StageNewton::StageNewton(const Model1D& model, const PointIntegratorOptions& opts)
    : model_(model), rm_(make_point_integrator("return-map", model, opts)) {}
StageNewton::~StageNewton() = default;

// r = x - a - gamma f(x) over the unknowns, st the full state of x (the other components as
// they are in st); returns |r|_w.
double StageNewton::residual(const double* x, const double* a, State1D& st, double eps_dot, double gamma,
                             int n, const int* comp, const double* w, double* r) const {
  std::array<double, kN> v = st.pack();
  for (int k = 0; k < n; ++k) v[comp[k]] = x[k];
  st = State1D::unpack(v.data());
  State1D d;
  model_.rates(st, eps_dot, d);
  const auto dv = d.pack();
  for (int k = 0; k < n; ++k) r[k] = x[k] - a[k] - gamma * dv[comp[k]];
  return wrms(r, w, n);
}

bool StageNewton::solve(const State1D& a_state, double eps_dot, double gamma, int n, const int* comp,
                        const double* w, double tol, int max_iters, State1D& z) {
  z = a_state;
  bool rm_ok = true;
  try {
    rm_->advance(z, eps_dot, gamma);
  } catch (const SolverError& e) {
    z = a_state;  // Newton starts from a
    rm_ok = false;
    rm_what_ = e.what();
    ++rm_fails;
  }
  const auto av = a_state.pack(), zv = z.pack();
  double x[kN], a[kN], r[kN], d[kN], xt[kN], rt[kN], M[kN * kN];
  int perm[kN];
  for (int k = 0; k < n; ++k) {
    x[k] = zv[comp[k]];
    a[k] = av[comp[k]];
  }
  State1D st = z;
  double rn = residual(x, a, st, eps_dot, gamma, n, comp, w, r);
  NewtonTest test;
  double del = 0.0;
  for (int it = 0; it < max_iters; ++it) {
    Jacobian6 J;
    model_.jacobian(st, eps_dot, J);
    for (int p = 0; p < n; ++p)
      for (int q = 0; q < n; ++q) M[p * n + q] = (p == q ? 1.0 : 0.0) - gamma * J[comp[p]][comp[q]];
    if (!linalg::lu_factor(M, perm, n)) {
      why_ = fmt::format("singular Newton matrix I - gamma J (gamma = {:.3g} s)", gamma);
      ++fails;
      return false;
    }
    for (int k = 0; k < n; ++k) d[k] = -r[k];
    linalg::lu_solve(M, perm, d, n);
    ++iters;
    del = wrms(d, w, n);
    // The full step, unless it increases the residual: then halve it (the power-law flow makes
    // the full Newton step overshoot far from the solution).
    double lambda = 1.0;
    if (!(it == 0 && del <= tol)) {
      for (int ls = 0;; ++ls) {
        for (int k = 0; k < n; ++k) xt[k] = x[k] + lambda * d[k];
        State1D stt = st;
        const double rtn = residual(xt, a, stt, eps_dot, gamma, n, comp, w, rt);
        if ((rtn == rtn && rtn <= (1.0 - 1e-4 * lambda) * rn) || ls == kLineSearchHalvings) {
          std::copy(xt, xt + n, x);
          std::copy(rt, rt + n, r);
          st = stt;
          rn = rtn;
          break;
        }
        lambda *= 0.5;
        ++damped;
      }
    } else {
      for (int k = 0; k < n; ++k) x[k] += d[k];
      std::array<double, kN> v = st.pack();
      for (int k = 0; k < n; ++k) v[comp[k]] = x[k];
      st = State1D::unpack(v.data());
    }
    const NewtonTest::Result res = test(lambda * del, tol);
    if (res == NewtonTest::converged) {
      z = st;
      return true;
    }
    if (res == NewtonTest::diverged && lambda == 1.0) break;
  }
  why_ = fmt::format("Newton did not converge in {} iterations (last update norm {:.3g}, tolerance {:.3g}, "
                     "gamma = {:.3g} s){}",
                     test.iterations(), del, tol, gamma, rm_ok ? "" : "; the return map had failed: " + rm_what_);
  ++fails;
  return false;
}

}  // namespace smawave
