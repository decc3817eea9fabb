// Cell-local Newton for the imex stage (see cell_newton.hpp).
#include "cell_newton.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <nvector/nvector_serial.h>

#include "smawave/core/error.hpp"
#include "smawave/core/small_lu.hpp"

namespace smawave::mol {

namespace {
constexpr int kMaxBlock = 6;
constexpr int kLineSearchHalvings = 4;

double wrms(const double* x, const double* w, int n) noexcept {
  double s = 0.0;
  for (int k = 0; k < n; ++k) s += (x[k] * w[k]) * (x[k] * w[k]);
  return std::sqrt(s / n);
}
}  // namespace

bool CellNewton::applies(const RodSystem& sys) {
  return sys.layout().inelastic() && sys.scene().material.rate_source == RateSource::nominal;
}

CellNewton::CellNewton(RodSystem& sys, StageOwner owner) : sys_(sys), owner_(owner) {
  PointIntegratorOptions o = sys.scene().solver.point;
  rm_ = make_point_integrator("return-map", sys.model(), o);
  const auto n = static_cast<std::size_t>(sys.layout().size());
  for (auto* v : {&a_, &b_, &z_, &zk_, &f_, &fr_}) v->resize(n);
  max_iters = 8;
}

double CellNewton::residual(const double* x, const double* a, double gamma, double* r) const {
  const Layout& lay = sys_.layout();
  State1D st{};
  std::array<double, 6> v = st.pack();
  for (int k = 0; k < lay.nblock; ++k) v[lay.model_index[k]] = x[k];
  st = State1D::unpack(v.data());
  State1D d;
  sys_.model().rates(st, 0.0, d);
  const auto dv = d.pack();
  for (int k = 0; k < lay.nblock; ++k) r[k] = x[k] - a[k] - gamma * dv[lay.model_index[k]];
  return wrms(r, w_, lay.nblock);
}

bool CellNewton::polish(int i, double t, double* x, const double* a, const double* w, double gamma,
                        double tol) {
  const Layout& lay = sys_.layout();
  const int nb = lay.nblock;
  w_ = w;
  double r[kMaxBlock], d[kMaxBlock], xt[kMaxBlock], rt[kMaxBlock], M[kMaxBlock * kMaxBlock];
  int perm[kMaxBlock];
  double rn = residual(x, a, gamma, r);
  NewtonTest test;
  double del = 0.0;
  for (int it = 0; it < max_iters; ++it) {
    State1D st{};
    std::array<double, 6> v = st.pack();
    for (int k = 0; k < nb; ++k) v[lay.model_index[k]] = x[k];
    st = State1D::unpack(v.data());
    Jacobian6 J;
    sys_.model().jacobian(st, 0.0, J);
    for (int p = 0; p < nb; ++p)
      for (int q = 0; q < nb; ++q)
        M[p * nb + q] = (p == q ? 1.0 : 0.0) - gamma * J[lay.model_index[p]][lay.model_index[q]];
    if (!linalg::lu_factor(M, perm, nb)) {
      failure_ = fmt::format("cell {} at t = {:.6g} s: singular Newton matrix I - gamma J (gamma = {:.3g} s)",
                             i, t, gamma);
      return false;
    }
    for (int k = 0; k < nb; ++k) d[k] = -r[k];
    linalg::lu_solve(M, perm, d, nb);
    ++iters_;
    ++last_iters;
    del = wrms(d, w, nb);
    // The full step, unless it increases the residual: then halve it (the power-law flow makes
    // the full Newton step overshoot far from the solution).
    double lambda = 1.0;
    if (!(it == 0 && del <= tol)) {
      for (int ls = 0;; ++ls) {
        for (int k = 0; k < nb; ++k) xt[k] = x[k] + lambda * d[k];
        const double rtn = residual(xt, a, gamma, rt);
        if ((rtn == rtn && rtn <= (1.0 - 1e-4 * lambda) * rn) || ls == kLineSearchHalvings) {
          std::copy(xt, xt + nb, x);
          std::copy(rt, rt + nb, r);
          rn = rtn;
          break;
        }
        lambda *= 0.5;
        ++damped_;
      }
    } else {
      for (int k = 0; k < nb; ++k) x[k] += d[k];
    }
    const NewtonTest::Result res = test(lambda * del, tol);
    if (res == NewtonTest::converged) return true;
    if (res == NewtonTest::diverged && lambda == 1.0) break;
  }
  failure_ = fmt::format("cell {} at t = {:.6g} s: Newton did not converge in {} iterations (last update "
                         "norm {:.3g}, tolerance {:.3g}, gamma = {:.3g} s)",
                         i, t, test.iterations(), del, tol, gamma);
  return false;
}

bool CellNewton::relax_cells(double t, const double* b, double* z, const double* w, double gamma, double tol) {
  const Layout& lay = sys_.layout();
  const int m = lay.per_cell, N = lay.cells;
  const Model1D& model = sys_.model();
  for (int i = 0; i < N; ++i) {
    const State1D sa = sys_.cell_state(b, i);
    if (model.elastic(sa, 0.0)) continue;  // f = 0: z = b
    State1D sz = sa;
    bool rm_ok = true;
    try {
      rm_->advance(sz, 0.0, gamma);
    } catch (const SolverError& e) {
      sz = sa;  // the Newton iteration starts from b
      rm_what_ = e.what();
      rm_ok = false;
      ++rm_fails_;
    }
    ++cells_;
    const std::size_t o = static_cast<std::size_t>(i) * m;
    sys_.set_cell_state(z, i, sz);
    if (!polish(i, t, z + o, b + o, w + o, gamma, tol)) {
      ++fails_;
      if (!rm_ok) failure_ += "; the return map had failed: " + rm_what_;
      return false;
    }
  }
  return true;
}

int CellNewton::solve(N_Vector, N_Vector zcor, N_Vector w, double tol, void* mem) {
  StageSystem st;
  if (!stage_system(owner_, mem, st)) return SUN_NLS_MEM_NULL;
  const Layout& lay = sys_.layout();
  const long n = lay.size();
  for (long j = 0; j < n; ++j) a_[j] = st.pred[j] + st.ssign * st.s[j];
  const double* wd = N_VGetArrayPointer(w);
  last_iters = 0;
  last_fails = 0;
  ++solves_;
  if (owner_ == StageOwner::arkstep) {
    // The relaxation alone: one pass of cell solves.
    std::copy(a_.begin(), a_.end(), z_.begin());
    if (!relax_cells(st.t, a_.data(), z_.data(), wd, st.gamma, tol)) {
      last_fails = 1;
      return SUN_NLS_CONV_RECVR;
    }
    finish(st.t, a_.data(), st.gamma);
  } else {
    // The whole right-hand side (CVODE): z = a + gamma (wave(z) + relax(z)) by the nonlinear
    // block-Jacobi iteration z_{k+1} = cell solves of b_k = a + gamma wave(z_k), from the predictor.
    // The wave part couples neighbours with gamma c / dx per iteration: it contracts when the
    // step is below about the CFL step and diverges (a recoverable failure: CVODE cuts the
    // step) above it.
    std::copy(st.pred, st.pred + n, zk_.begin());
    NewtonTest test;
    for (int it = 0;; ++it) {
      sys_.rhs_wave(st.t, zk_.data(), f_.data());
      for (long j = 0; j < n; ++j) b_[j] = a_[j] + st.gamma * f_[j];
      std::copy(b_.begin(), b_.end(), z_.begin());
      if (!relax_cells(st.t, b_.data(), z_.data(), wd, st.gamma, tol)) {
        last_fails = 1;
        return SUN_NLS_CONV_RECVR;
      }
      finish(st.t, b_.data(), st.gamma);
      double del = 0.0;
      for (long j = 0; j < n; ++j) {
        const double d = (z_[j] - zk_[j]) * wd[j];
        del += d * d;
      }
      del = std::sqrt(del / static_cast<double>(n));
      std::swap(z_, zk_);
      ++outer_;
      const NewtonTest::Result r = test(del, tol);
      if (r == NewtonTest::converged) break;
      if (r == NewtonTest::diverged || it + 1 >= max_iters) {
        failure_ = fmt::format("t = {:.6g} s: the block-Jacobi iteration over the wave coupling {} after {} "
                               "iterations (update norm {:.3g}, tolerance {:.3g}, gamma = {:.3g} s)",
                               st.t, r == NewtonTest::diverged ? "diverged" : "did not converge", it + 1,
                               del, tol, st.gamma);
        ++outer_fails_;
        last_fails = 1;
        return SUN_NLS_CONV_RECVR;
      }
    }
    std::swap(z_, zk_);
  }
  double* c = N_VGetArrayPointer(zcor);
  for (long j = 0; j < n; ++j) c[j] = z_[j] - st.pred[j];
  return SUN_NLS_SUCCESS;
}

// The energies: z = b + gamma f(z) for the trailing scalars D and H (f = 0 for W and in the
// cells outside the blocks).
void CellNewton::finish(double t, const double* b, double gamma) {
  const Layout& lay = sys_.layout();
  sys_.rhs_relax(t, z_.data(), fr_.data());
  for (long j = lay.iW() + 1; j < lay.size(); ++j) z_[j] = b[j] + gamma * fr_[j];
}

void CellNewton::stats(std::map<std::string, double>& s) const {
  s["cell_newton_solves"] = double(solves_);
  s["cell_newton_cells"] = double(cells_);
  s["cell_newton_iters"] = double(iters_);
  s["cell_newton_damped"] = double(damped_);
  s["cell_newton_fails"] = double(fails_);
  s["cell_newton_rm_fails"] = double(rm_fails_);
  if (owner_ == StageOwner::cvode) {
    s["cell_newton_outer_iters"] = double(outer_);
    s["cell_newton_outer_fails"] = double(outer_fails_);
  }
}

}  // namespace smawave::mol
