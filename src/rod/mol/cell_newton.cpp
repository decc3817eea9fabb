// Cell-local Newton for the imex stage (see cell_newton.hpp).
#include "cell_newton.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <nvector/nvector_serial.h>


namespace smawave::mol {

bool CellNewton::applies(const RodSystem& sys) {
  return sys.layout().inelastic() && sys.scene().material.rate_source == RateSource::nominal;
}

CellNewton::CellNewton(RodSystem& sys, StageOwner owner)
    : sys_(sys), owner_(owner), stage_(sys.model(), sys.scene().solver.point) {
  const auto n = static_cast<std::size_t>(sys.layout().size());
  for (auto* v : {&a_, &b_, &z_, &zk_, &f_, &fr_}) v->resize(n);
  max_iters = 8;
}

bool CellNewton::relax_cells(double t, const double* b, double* z, const double* w, double gamma, double tol) {
  const Layout& lay = sys_.layout();
  const int m = lay.per_cell, N = lay.cells;
  const Model1D& model = sys_.model();
  for (int i = 0; i < N; ++i) {
    const State1D sa = sys_.cell_state(b, i);
    if (model.elastic(sa, 0.0)) continue;  // f = 0: z = b
    ++cells_;
    State1D sz;
    if (!stage_.solve(sa, 0.0, gamma, lay.nblock, lay.model_index.data(), w + static_cast<std::size_t>(i) * m,
                      tol, max_iters, sz)) {
      failure_ = fmt::format("cell {} at t = {:.6g} s: {}", i, t, stage_.why());
      return false;
    }
    sys_.set_cell_state(z, i, sz);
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
  const long it0 = stage_.iters;
  auto done = [&](int flag) {  // the Newton iterations of this solve, for the integrator's count
    last_iters = stage_.iters - it0;
    if (flag != SUN_NLS_SUCCESS) last_fails = 1;
    return flag;
  };
  if (owner_ == StageOwner::arkstep) {
    // The relaxation alone: one pass of cell solves.
    std::copy(a_.begin(), a_.end(), z_.begin());
    if (!relax_cells(st.t, a_.data(), z_.data(), wd, st.gamma, tol)) {
      return done(SUN_NLS_CONV_RECVR);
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
        return done(SUN_NLS_CONV_RECVR);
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
        return done(SUN_NLS_CONV_RECVR);
      }
    }
    std::swap(z_, zk_);
  }
  double* c = N_VGetArrayPointer(zcor);
  for (long j = 0; j < n; ++j) c[j] = z_[j] - st.pred[j];
  return done(SUN_NLS_SUCCESS);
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
  s["cell_newton_iters"] = double(stage_.iters);
  s["cell_newton_damped"] = double(stage_.damped);
  s["cell_newton_fails"] = double(stage_.fails);
  s["cell_newton_rm_fails"] = double(stage_.rm_fails);
  if (owner_ == StageOwner::cvode) {
    s["cell_newton_outer_iters"] = double(outer_);
    s["cell_newton_outer_fails"] = double(outer_fails_);
  }
}

}  // namespace smawave::mol
