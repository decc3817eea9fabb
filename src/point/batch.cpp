// Batched SUNDIALS integration of the inelastic points of one rod step: see batch.hpp.
//
// Vectors have room for `cap` blocks (m rounded up to a multiple of an eighth of the power of
// two above it, at least 8); the m active points fill the first m blocks, the rest are inert
// padding (zero rates, zero error) that every vector operation still pays for. The solver memory
// is rebuilt only when m exceeds cap or falls below 3/4 of it, so a set of points whose size
// changes slowly rebuilds now and then, never per call at a steady size.
#include "batch.hpp"

#include <arkode/arkode_arkstep.h>
#include <arkode/arkode_erkstep.h>
#include <cvode/cvode.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <vector>

#include "common.hpp"
#include "smawave/core/small_lu.hpp"
#include "smawave/sundials/serial_ops.hpp"
#include "smawave/sundials/task_local_nls.hpp"
#include "arkode_options.hpp"

namespace smawave::detail {

namespace {

constexpr int B = State1D::size;  // block size

class Engine;
thread_local std::vector<double>* tl_block_norms = nullptr;  // the solving engine's record
// Work since the last norm: +2 per nonlinear solve, +1 per right-hand side. ARKODE and CVODE
// also take the norm of the solution itself once per step ("too much accuracy" check), right
// after the previous step's error test; an error test follows the stages (a nonlinear solve, or
// two or more explicit stages), so only a norm after work >= 2 is recorded.
thread_local int tl_work = 0;

// Worst block's weighted RMS norm: max over blocks of sqrt(sum_6 (x w)^2 / 6), over the
// components with id > 0 when a mask is given.
realtype block_max_wrms_masked(N_Vector x, N_Vector w, N_Vector id) {
  const double* xd = NV_DATA_S(x);
  const double* wd = NV_DATA_S(w);
  const double* md = id ? NV_DATA_S(id) : nullptr;
  const sunindextype n = NV_LENGTH_S(x);
  double worst = 0.0;
  // Each block's largest norm over the call's error tests is kept for the per-point step estimate.
  double* rec = (tl_block_norms && !md && tl_work >= 2 && tl_block_norms->size() * B >= static_cast<std::size_t>(n))
                    ? tl_block_norms->data() : nullptr;
  tl_work = 0;
  for (sunindextype k = 0; k < n; k += B) {
    double s = 0.0;
    for (int i = 0; i < B; ++i) {
      const double v = (!md || md[k + i] > 0.0) ? xd[k + i] * wd[k + i] : 0.0;
      s += v * v;
    }
    if (rec) rec[k / B] = std::max(rec[k / B], s);
    worst = std::max(worst, s);
  }
  return std::sqrt(worst / B);
}
realtype block_max_wrms(N_Vector x, N_Vector w) { return block_max_wrms_masked(x, w, nullptr); }

// The LU of an n x n block (n = 0..6) with the size fixed at compile time (small_lu.hpp).
bool factor_n(double* A, int* piv, int n) noexcept {
  switch (n) {
    case 0: return true;
    case 1: return linalg::lu_factor<1>(A, piv);
    case 2: return linalg::lu_factor<2>(A, piv);
    case 3: return linalg::lu_factor<3>(A, piv);
    case 4: return linalg::lu_factor<4>(A, piv);
    case 5: return linalg::lu_factor<5>(A, piv);
    default: return linalg::lu_factor<6>(A, piv);
  }
}
class Engine final : public BatchEngine, private TaskLocalSolver {
 public:
  Engine(BatchKind kind, std::string name, const Model1D& m, const PointIntegratorOptions& o)
      : kind_(kind), name_(std::move(name)), model_(m), opts_(o), ctx_(make_context()) {}

  void solve(State1D* const* y, const double* eps_dot, std::size_t m, double dt, double& h_hint,
             double* h_point, PointStats& stats) override {
    if (m == 0) return;
    // CVODE continues from the end of its last call, with its order and step history, when the
    // same points come back unchanged (a stable group of the rod); else it restarts at order 1.
    const bool cont = continues(y, m);
    if (cont) ++stats.continued;
    const double h0 = (opts_.fixed_step <= 0.0 && h_hint > 0.0) ? std::min(h_hint, dt) : 0.0;
    load(y, eps_dot, m, dt, cont, h0);
    double* v = NV_DATA_S(y_.get());
    const double t_end = t0_ + dt;
    double t = t0_;
    const long nls_rhs0 = nls_rhs_, nls_jac0 = nls_jac_, nls_lu0 = nls_lu_, nls_it0 = nls_iters_;
    int flag = 0;
    std::fill(norms_.begin(), norms_.end(), 0.0);
    tl_block_norms = &norms_;
    tl_work = 0;
    while (t < t_end) {
      flag = evolve(t_end, t);
      if (flag < 0) break;
    }
    tl_block_norms = nullptr;
    guard_.rethrow_if_any();
    rethrow_if_any();  // from the nonlinear solve
    Counters c = counters();
    const long lm = static_cast<long>(m);
    stats.steps += c.nst * lm;
    stats.rhs_evals += c.nfe * lm + (nls_rhs_ - nls_rhs0);
    stats.jac_evals += nls_jac_ - nls_jac0;
    stats.nonlin_iters += nls_iters_ - nls_it0;
    stats.lin_setups += nls_lu_ - nls_lu0;
    stats.error_test_fails += c.netf;
    stats.conv_fails += c.ncf;
    if (flag < 0) sundials::check(flag, family(), name_, evolve_name(), t);
    for (std::size_t i = 0; i < m; ++i) {
      State1D s = State1D::unpack(v + B * i);
      snap_saturation(model_, s);
      require_finite(s, name_, t);
    }
    for (std::size_t i = 0; i < m; ++i) {
      State1D s = State1D::unpack(v + B * i);
      snap_saturation(model_, s);
      *y[i] = s;
    }
    if (kind_ == BatchKind::bdf && opts_.fixed_step <= 0.0) {
      ids_.assign(y, y + m);
      t0_ = t_end;
      cont_ = true;
    }
    if (c.hcur > 0.0) h_hint = c.hcur;
    // Each point's own next step: the mean step of the call scaled by the point's worst error
    // over the call's error tests (the last step, cut by the stop time, would understate it), as
    // ARKODE's controller scales it (safety 0.96, error bias 1.5, exponent -1/(p+1) for an
    // embedding of order p), within [0.1, 10] times the mean step.
    const double h_mean = c.nst > 0 ? dt / static_cast<double>(c.nst) : 0.0;
    for (std::size_t i = 0; i < m; ++i) {
      const double e = norms_[i];  // squared block norm times B
      // (Not after SUNDIALS' own initial-step estimate, h0 = 0, whose trial norms are recorded too.)
      if (kind_ != BatchKind::bdf && h0 > 0.0 && h_mean > 0.0 && opts_.fixed_step <= 0.0) {
        const double err = 1.5 * std::sqrt(e / B);
        const double f = err > 0.0 ? 0.96 * std::pow(err, -1.0 / (embedding_order_ + 1)) : 10.0;
        h_point[i] = h_mean * std::clamp(f, 0.1, 10.0);
      } else {
        h_point[i] = h_hint;
      }
    }
  }

 private:
  // The points into the solution vector (unless CVODE goes on with them), their rates, and the
  // integrator (re)started or told its next stop time t0_ + dt.
  void load(State1D* const* y, const double* eps_dot, std::size_t m, double dt, bool cont, double h0) {
    cont_ = false;
    if (!cont) {
      if (m > cap_ || (cap_ > kMinCap && 4 * m < 3 * cap_)) build(capacity(m));
      m_ = m;
      double* v = NV_DATA_S(y_.get());
      for (std::size_t i = 0; i < m; ++i) y[i]->store(v + B * i);
      std::fill(v + B * m, v + B * cap_, 0.0);
    }
    for (std::size_t i = 0; i < m; ++i) eps_[i] = eps_dot[i];
    ++epoch_;  // new points (or rates) in the slots: no block's LU is valid (without touching every block)
    if (cont) {
      check(CVodeSetStopTime(cv_.get(), t0_ + dt), "CVodeSetStopTime");
      return;
    }
    reinit(h0, dt);
    t0_ = 0.0;
  }

  // The same points as the last call, each unchanged since (CVODE's solution there, bitwise: a
  // point snapped to saturation, or moved by anything else, restarts the solve).
  bool continues(State1D* const* y, std::size_t m) const override {
    if (!cont_ || m != m_ || ids_.size() != m) return false;
    const double* v = NV_DATA_S(y_.get());
    double s[B];
    for (std::size_t i = 0; i < m; ++i) {
      if (ids_[i] != y[i]) return false;
      y[i]->store(s);
      if (std::memcmp(s, v + B * i, sizeof s) != 0) return false;
    }
    return true;
  }

  static constexpr std::size_t kMinCap = 8;
  static std::size_t capacity(std::size_t m) noexcept {
    const std::size_t q = std::max<std::size_t>(kMinCap, std::bit_ceil(m) / 8);
    return (m + q - 1) / q * q;
  }

  // A block's Newton matrix I - gamma J on its coupled components only: a component whose row
  // and column of J are zero off the diagonal (transforming: eps_p, b, R; plastic: eps_tr, a)
  // is solved alone (dinv = 1 / (1 - gamma J_ii)). The LU of the coupled n x n part does the
  // same operations, in the same order, as the 6 x 6 LU did on them (the others only added
  // zeros): the same results, a third of the work.
  struct Block {
    double A[B * B];  // LU of the coupled part, n x n
    int piv[B];
    int n = 0;
    int comp[B];       // its components
    double dinv[B];    // per component: 1 / (1 - gamma J_ii) where decoupled
    double gamma = 0.0;
    bool valid = false;
    unsigned long epoch = 0;  // the solve() whose point it factored
  };
  struct Counters {
    long nst = 0, nfe = 0, netf = 0, ncf = 0;
    double hcur = 0.0;
  };

  void check(int flag, const char* fn) const {
    if (flag < 0) sundials::check(flag, Family::other, name_, fn, 0.0);  // "flag <value>"
  }

  void build(std::size_t cap) {
    ark_ = ArkMem();
    erk_ = ErkMem();
    cv_ = CvMem();
    nls_.reset();
    cap_ = cap;
    const sunindextype n = static_cast<sunindextype>(B * cap);
    y_ = NVector(N_VNew_Serial(n, ctx_.get()));
    if (!y_) throw SolverError(name_, "N_VNew_Serial", -1, "SUN_ERR_MEM", 0.0);
    // Clones (every internal vector of the integrator) copy these operations.
    sundials::use_compiled_serial_ops(y_.get());
    y_.get()->ops->nvwrmsnorm = block_max_wrms;
    y_.get()->ops->nvwrmsnormmask = block_max_wrms_masked;
    atol_ = NVector(N_VClone(y_.get()));
    if (!atol_) throw SolverError(name_, "N_VClone", -1, "SUN_ERR_MEM", 0.0);
    double* a = NV_DATA_S(atol_.get());
    for (std::size_t k = 0; k < cap; ++k)
      for (int i = 0; i < B; ++i) a[B * k + i] = opts_.atol[static_cast<std::size_t>(i)];
    N_VConst(0.0, y_.get());
    eps_.assign(cap, 0.0);
    norms_.assign(cap, -1.0);
    blocks_.assign(cap, Block{});
    saved_j_.assign(kind_ == BatchKind::bdf ? cap : 0, Jacobian6{});
    if (kind_ != BatchKind::erk) make_nls();
    if (kind_ == BatchKind::dirk) {
      ark_ = ArkMem(ARKStepCreate(nullptr, rhs, 0.0, y_.get(), ctx_.get()));
      if (!ark_) throw SolverError(name_, "ARKStepCreate", -1, "ARK_MEM_NULL", 0.0);
      void* m = ark_.get();
      check(ARKStepSetUserData(m, this), "ARKStepSetUserData");
      check(ARKStepSVtolerances(m, opts_.rtol, atol_.get()), "ARKStepSVtolerances");
      check(ARKStepSetNonlinearSolver(m, nls_->get()), "ARKStepSetNonlinearSolver");
      check(ARKStepSetDeduceImplicitRhs(m, SUNTRUE), "ARKStepSetDeduceImplicitRhs");
      // The same table as the per-point path (ARKODE's default SDIRK_5_3_4 unless named);
      // ARKODE_ESDIRK324L2SA_4_2_3 is the cheap L-stable choice (docs/perf/point.md).
      configure_arkstep(m, opts_, [this](int f, const char* fn) { check(f, fn); });
      max_iters = opts_.fixed_step > 0.0 ? std::max(opts_.max_iters, 3) : 3;
      check(ARKStepSetMaxNonlinIters(m, max_iters), "ARKStepSetMaxNonlinIters");
    } else if (kind_ == BatchKind::erk) {
      erk_ = ErkMem(ERKStepCreate(rhs, 0.0, y_.get(), ctx_.get()));
      if (!erk_) throw SolverError(name_, "ERKStepCreate", -1, "ARK_MEM_NULL", 0.0);
      void* m = erk_.get();
      check(ERKStepSetUserData(m, this), "ERKStepSetUserData");
      check(ERKStepSVtolerances(m, opts_.rtol, atol_.get()), "ERKStepSVtolerances");
      configure_erkstep(m, opts_, [this](int f, const char* fn) { check(f, fn); });
    } else {
      cv_ = CvMem(CVodeCreate(CV_BDF, ctx_.get()));
      if (!cv_) throw SolverError(name_, "CVodeCreate", -1, "CV_MEM_NULL", 0.0);
      void* m = cv_.get();
      check(CVodeInit(m, rhs, 0.0, y_.get()), "CVodeInit");
      check(CVodeSetUserData(m, this), "CVodeSetUserData");
      check(CVodeSVtolerances(m, opts_.rtol, atol_.get()), "CVodeSVtolerances");
      check(CVodeSetNonlinearSolver(m, nls_->get()), "CVodeSetNonlinearSolver");
      if (opts_.order > 0) check(CVodeSetMaxOrd(m, std::min(opts_.order, 5)), "CVodeSetMaxOrd");
      check(CVodeSetMaxNumSteps(m, opts_.max_steps), "CVodeSetMaxNumSteps");
      max_iters = 3;
      check(CVodeSetErrFile(m, nullptr), "CVodeSetErrFile");
    }
    base_ = {};
    embedding_order_ = 2;
    ARKodeButcherTable Bi = nullptr, Be = nullptr;
    if (kind_ == BatchKind::dirk && ARKStepGetCurrentButcherTables(ark_.get(), &Bi, &Be) == ARK_SUCCESS && Bi)
      embedding_order_ = Bi->p;
    if (kind_ == BatchKind::erk && ERKStepGetCurrentButcherTable(erk_.get(), &Be) == ARK_SUCCESS && Be)
      embedding_order_ = Be->p;
  }

  void make_nls() { nls_ = std::make_unique<TaskLocalNls>(ctx_.get(), static_cast<TaskLocalSolver&>(*this)); }

  void reinit(double h0, double tstop) {
    if (kind_ == BatchKind::dirk) {
      void* m = ark_.get();
      check(ARKStepReset(m, 0.0, y_.get()), "ARKStepReset");
      if (opts_.fixed_step <= 0.0) check(ARKStepSetInitStep(m, h0), "ARKStepSetInitStep");
      check(ARKStepSetStopTime(m, tstop), "ARKStepSetStopTime");
    } else if (kind_ == BatchKind::erk) {
      void* m = erk_.get();
      check(ERKStepReset(m, 0.0, y_.get()), "ERKStepReset");
      if (opts_.fixed_step <= 0.0) check(ERKStepSetInitStep(m, h0), "ERKStepSetInitStep");
      check(ERKStepSetStopTime(m, tstop), "ERKStepSetStopTime");
    } else {
      void* m = cv_.get();
      check(CVodeReInit(m, 0.0, y_.get()), "CVodeReInit");
      base_ = {};
      check(CVodeSetInitStep(m, h0), "CVodeSetInitStep");
      check(CVodeSetStopTime(m, tstop), "CVodeSetStopTime");
    }
  }

  int evolve(double tout, double& t) {
    if (kind_ == BatchKind::dirk) return ARKStepEvolve(ark_.get(), tout, y_.get(), &t, ARK_NORMAL);
    if (kind_ == BatchKind::erk) return ERKStepEvolve(erk_.get(), tout, y_.get(), &t, ARK_NORMAL);
    return CVode(cv_.get(), tout, y_.get(), &t, CV_NORMAL);
  }
  const char* evolve_name() const noexcept {
    return kind_ == BatchKind::dirk ? "ARKStepEvolve" : kind_ == BatchKind::erk ? "ERKStepEvolve" : "CVode";
  }
  Family family() const noexcept {
    return kind_ == BatchKind::dirk ? Family::arkstep : kind_ == BatchKind::erk ? Family::erkstep : Family::cvode;
  }

  // Counter differences since the last call (cumulative in ARKODE after Reset; CVodeReInit zeroes).
  Counters counters() {
    Counters now;
    if (kind_ == BatchKind::dirk) {
      void* m = ark_.get();
      long nfe = 0, nfi = 0;
      ARKStepGetNumSteps(m, &now.nst);
      ARKStepGetNumRhsEvals(m, &nfe, &nfi);
      now.nfe = nfe + nfi;
      ARKStepGetNumErrTestFails(m, &now.netf);
      ARKStepGetNumNonlinSolvConvFails(m, &now.ncf);
      ARKStepGetCurrentStep(m, &now.hcur);
    } else if (kind_ == BatchKind::erk) {
      void* m = erk_.get();
      ERKStepGetNumSteps(m, &now.nst);
      ERKStepGetNumRhsEvals(m, &now.nfe);
      ERKStepGetNumErrTestFails(m, &now.netf);
      ERKStepGetCurrentStep(m, &now.hcur);
    } else {
      void* m = cv_.get();
      CVodeGetNumSteps(m, &now.nst);
      CVodeGetNumRhsEvals(m, &now.nfe);
      CVodeGetNumErrTestFails(m, &now.netf);
      CVodeGetNumNonlinSolvConvFails(m, &now.ncf);
      CVodeGetCurrentStep(m, &now.hcur);
    }
    Counters d{now.nst - base_.nst, now.nfe - base_.nfe, now.netf - base_.netf,
               now.ncf - base_.ncf, now.hcur};
    base_ = now;
    return d;
  }

  static int rhs(sunrealtype, N_Vector yv, N_Vector ydot, void* user) {
    auto* self = static_cast<Engine*>(user);
    ++tl_work;
    return self->guard_([&] {
      const double* y = NV_DATA_S(yv);
      double* f = NV_DATA_S(ydot);
      for (std::size_t k = 0; k < self->m_; ++k) {
        State1D d;
        self->model_.rates(State1D::unpack(y + B * k), self->eps_[k], d);
        if (!finite(d)) return 1;
        d.store(f + B * k);
      }
      std::fill(f + B * self->m_, f + B * self->cap_, 0.0);
      return 0;
    });
  }

  // Task-local Newton (task_local_nls.hpp): every block solves r_b(c) = c - gamma f_b(pred_b + c)
  // - ssign s_b = 0 with its own (possibly reused) LU of I - gamma J_b and its own convergence
  // test (NewtonTest); converged blocks stop.
  int solve(N_Vector, N_Vector ycor, N_Vector w, double tol, void* mem) override {
    return newton(ycor, w, tol, mem);
  }

  int newton(N_Vector ycor, N_Vector w, double tol, void* mem) {
    tl_work += 2;
    StageSystem sys;
    if (!stage_system(kind_ == BatchKind::dirk ? StageOwner::arkstep : StageOwner::cvode, mem, sys))
      return SUN_NLS_MEM_NULL;
    const double* wd = NV_DATA_S(w);
    double* cd = NV_DATA_S(ycor);
    last_iters = 0;
    last_fails = 0;
    for (std::size_t k = 0; k < m_; ++k) {
      const int r = block_newton(k, sys.pred + B * k, sys.s + B * k, sys.ssign, wd + B * k, cd + B * k,
                                 sys.gamma, tol);
      if (r != SUN_NLS_SUCCESS) {
        last_fails = 1;
        return r;
      }
    }
    return SUN_NLS_SUCCESS;
  }

  // The LU of I - gamma J for block k: J fresh at x, or (x null, BDF only) the block's last one,
  // as SUNDIALS' linear-solver setup keeps it when only gamma changed.
  void factor(std::size_t k, const double* x, double eps_dot, double gamma) {
    Block& blk = blocks_[k];
    Jacobian6 fresh;
    const Jacobian6* J = &fresh;
    if (x) {
      model_.jacobian(State1D::unpack(x), eps_dot, fresh);
      if (!saved_j_.empty()) saved_j_[k] = fresh;
      ++nls_jac_;
    } else {
      J = &saved_j_[k];
    }
    const auto& Jm = *J;
    bool ok = true;
    blk.n = 0;
    for (int i = 0; i < B; ++i) {
      const auto ui = static_cast<std::size_t>(i);
      bool coupled = false;
      for (int j = 0; j < B; ++j) {
        const auto uj = static_cast<std::size_t>(j);
        if (j != i && (Jm[ui][uj] != 0.0 || Jm[uj][ui] != 0.0)) coupled = true;
      }
      blk.dinv[i] = 1.0;
      if (coupled) {
        blk.comp[blk.n++] = i;
      } else {
        const double a = 1.0 - gamma * Jm[ui][ui];
        if (!(std::abs(a) > 0.0) || !std::isfinite(a)) ok = false;
        blk.dinv[i] = 1.0 / a;
      }
    }
    const int n = blk.n;
    for (int p = 0; p < n; ++p)
      for (int q = 0; q < n; ++q)
        blk.A[p * n + q] = (p == q ? 1.0 : 0.0) - gamma * Jm[static_cast<std::size_t>(blk.comp[p])][static_cast<std::size_t>(blk.comp[q])];
    blk.valid = ok && factor_n(blk.A, blk.piv, n);
    blk.epoch = epoch_;
    blk.gamma = gamma;
    ++nls_lu_;
  }

  // d <- (I - gamma J)^-1 d for block blk: its coupled part by the n x n LU, its decoupled
  // components by dinv (1 where coupled: those are overwritten).
  template <int N>
  static void solve_fixed(const Block& blk, double* d) noexcept {
    double r[N > 0 ? N : 1];
    for (int q = 0; q < N; ++q) r[q] = d[blk.comp[q]];
    if constexpr (N > 0) linalg::lu_solve<N>(blk.A, blk.piv, r);
    for (int i = 0; i < B; ++i) d[i] = d[i] * blk.dinv[i];
    for (int q = 0; q < N; ++q) d[blk.comp[q]] = r[q];
  }
  static void solve_block(const Block& blk, double* d) noexcept {
    switch (blk.n) {
      case 0: return solve_fixed<0>(blk, d);
      case 1: return solve_fixed<1>(blk, d);
      case 2: return solve_fixed<2>(blk, d);
      case 3: return solve_fixed<3>(blk, d);
      case 4: return solve_fixed<4>(blk, d);
      case 5: return solve_fixed<5>(blk, d);
      default: return solve_fixed<6>(blk, d);
    }
  }

  int block_newton(std::size_t k, const double* pred, const double* s, double ssign, const double* w,
                   double* c, double gamma, double tol) {
    Block& blk = blocks_[k];
    double c0[B];
    std::copy(c, c + B, c0);
    for (int attempt = 0; attempt < 2; ++attempt) {
      bool fresh = false;
      // A new call (or a failed iteration) takes a fresh Jacobian. A change of gamma by more than
      // 20 % refactors: CVODE's BDF with the call's Jacobian (as SUNDIALS' setup does; its steps
      // grow from order 1 in every call), the DIRK with a fresh one (measured: the kept one cost
      // it accuracy on the Fig. 10 rod, docs/perf/point.md).
      const bool stale = !blk.valid || blk.epoch != epoch_ || attempt > 0;
      if (stale || std::abs(gamma / blk.gamma - 1.0) > 0.2) {
        double x[B];
        for (int i = 0; i < B; ++i) x[i] = pred[i] + c[i];
        fresh = stale || kind_ != BatchKind::bdf;
        factor(k, fresh ? x : nullptr, eps_[k], gamma);
        if (!blk.valid) return SUN_NLS_CONV_RECVR;
      }
      NewtonTest test;
      bool ok = false;
      // The block's vectors in locals (the N_Vector pointers may alias as far as the compiler
      // knows); the same arithmetic in the same order as on the vectors.
      double cl[B], pl[B], sl[B], wl[B];
      for (int i = 0; i < B; ++i) {
        cl[i] = c[i];
        pl[i] = pred[i];
        sl[i] = ssign * s[i];
        wl[i] = w[i];
      }
      int its = 0;
      for (; its < max_iters;) {
        double x[B], d[B];
        for (int i = 0; i < B; ++i) x[i] = pl[i] + cl[i];
        State1D f;
        model_.rates(State1D::unpack(x), eps_[k], f);
        ++its;
        const auto fv = f.pack();
        for (int i = 0; i < B; ++i) d[i] = -(cl[i] - gamma * fv[static_cast<std::size_t>(i)] - sl[i]);
        solve_block(blk, d);
        double del = 0.0;
        for (int i = 0; i < B; ++i) {
          cl[i] += d[i];
          del += (d[i] * wl[i]) * (d[i] * wl[i]);
        }
        const NewtonTest::Result r = test(std::sqrt(del / B), tol);
        if (r == NewtonTest::converged) { ok = true; break; }
        if (r == NewtonTest::diverged) break;
      }
      nls_rhs_ += its;
      nls_iters_ += its;
      last_iters += its;
      std::copy(cl, cl + B, c);
      if (ok) return SUN_NLS_SUCCESS;
      std::copy(c0, c0 + B, c);
      if (fresh) break;  // a fresh Jacobian did not help: let the integrator cut the step
    }
    blk.valid = false;
    return SUN_NLS_CONV_RECVR;
  }

  BatchKind kind_;
  std::string name_;
  const Model1D& model_;
  PointIntegratorOptions opts_;
  Context ctx_;
  NVector y_, atol_;
  ArkMem ark_;
  ErkMem erk_;
  CvMem cv_;
  std::unique_ptr<TaskLocalNls> nls_;
  CallbackGuard guard_;
  std::size_t cap_ = 0, m_ = 0;
  std::vector<double> eps_, norms_;
  std::vector<Block> blocks_;
  std::vector<Jacobian6> saved_j_;  // BDF: each block's last Jacobian
  Counters base_;
  long nls_rhs_ = 0, nls_jac_ = 0, nls_lu_ = 0, nls_iters_ = 0;
  unsigned long epoch_ = 1;
  // CVODE's continuation: the last call's points, its end time, and whether it may go on.
  std::vector<State1D*> ids_;
  double t0_ = 0.0;
  bool cont_ = false;
  int embedding_order_ = 2;  // of the ARKODE table: the exponent of the per-point step estimate
};

}  // namespace

std::unique_ptr<BatchEngine> make_batch_engine(BatchKind kind, std::string name, const Model1D& m,
                                               const PointIntegratorOptions& o) {
  return std::make_unique<Engine>(kind, std::move(name), m, o);
}

}  // namespace smawave::detail
