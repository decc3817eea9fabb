// Point integrators built on SUNDIALS 6.4: arkode-dirk (ARKStep, implicit DIRK, dense direct
// linear solver with the analytic Jacobian of Model1D), arkode-erk (ERKStep, adaptive explicit)
// and cvode-bdf (CVODE BDF, dense direct, analytic Jacobian).
//
// Per advance(): the elastic trial first (no solver call when it stays inside both thresholds);
// otherwise re-initialise at t = 0 with the current state (memory is created once per object:
// ARKStep/ERKStep ReInit on the first call and Reset after it, CVODE CVodeReInit), initial step
// from hint->h_last (the step the controller wanted next at the end of the previous call), stop
// time dt. Kinks of the right-hand side are located by rootfinding
// on g = (F_tr, F_p, |eps_tr| - eps_m); at a root the solver is re-initialised at the root so no
// step straddles the switch (one-step and multistep methods alike), |eps_tr| is snapped onto
// eps_m at saturation, and after 20 restarts in one call rootfinding is switched off for the
// rest of that call (a safeguard against chattering; never observed in the tests).
#include <arkode/arkode_arkstep.h>
#include <arkode/arkode_erkstep.h>
#include <cvode/cvode.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_newton.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <vector>

#include "batch.hpp"
#include "stage_nls.hpp"
#include "smawave/sundials/small_dense_ls.hpp"
#include "smawave/sundials/serial_ops.hpp"
#include "common.hpp"
#include "arkode_options.hpp"

namespace smawave::detail {

namespace {

constexpr int kRoots = 3;
constexpr int kMaxRestarts = 20;

class SundialsBase : public PointIntegrator {
 public:
  SundialsBase(const Model1D& m, const PointIntegratorOptions& o)
      : PointIntegrator(m), opts_(o), ctx_(make_context()) {
    y_ = NVector(N_VNew_Serial(State1D::size, ctx_.get()));
    atol_ = NVector(N_VNew_Serial(State1D::size, ctx_.get()));
    if (!y_ || !atol_) throw SolverError("sundials", "N_VNew_Serial", -1, "SUN_ERR_MEM", 0.0);
    sundials::use_compiled_serial_ops(y_.get());  // the solver's vectors are clones of y_
    double* a = N_VGetArrayPointer(atol_.get());
    for (int i = 0; i < State1D::size; ++i) a[i] = opts_.atol[static_cast<std::size_t>(i)];
  }

  double tangent() const noexcept override { return tangent_; }

  void advance(State1D& y, double eps_dot, double dt, PointHint* hint) final {
    if (elastic_trial(model_, stats_, y, eps_dot, dt, tangent_)) return;
    const State1D w = y;
    eps_dot_ = eps_dot;
    double h0 = 0.0;
    if (opts_.fixed_step <= 0.0 && hint && hint->h_last > 0.0) h0 = std::min(hint->h_last, dt);
    State1D out;
    try {
      out = integrate(w, dt, h0);
    } catch (const SolverError&) {
      const bool fixed = opts_.fixed_step > 0.0 && set_fixed_step(opts_.fixed_step);
      if (!has_globalisation() && !fixed) throw;
      const std::exception_ptr first = std::current_exception();
      try {
        out = rescue(w, dt, h0, fixed);
      } catch (const SolverError&) {
        std::rethrow_exception(first);  // the solver's own diagnosis of the call, not the rescue's
      }
    }
    tangent_ = model_.modulus(out);
    y = out;
    if (hint) hint->h_last = last_step_;
  }

  void advance_batch(State1D* const* y, const double* eps_dot, PointHint* const* hint,
                     std::size_t n, double dt, PointHint* batch_hint) final {
    if (!opts_.batch) {
      PointIntegrator::advance_batch(y, eps_dot, hint, n, dt, batch_hint);
      return;
    }
    for (auto& g : groups_) g.clear();
    pending_.clear();
    pending_y_.clear();
    for (std::size_t i = 0; i < n; ++i) {
      if (elastic_trial(model_, stats_, *y[i], eps_dot[i], dt, tangent_)) continue;
      const double h = hint && hint[i] ? hint[i]->h_last : 0.0;
      const int g = group_of(h, dt, batch_kind() == BatchKind::erk ? kGroupsExplicit : kGroups);
      if (!smooth(*y[i], eps_dot[i], dt) || g < 0) {
        // A flow may switch within the step (or the point wants a step far below the call's):
        // one solve of its own with rootfinding, so that it does not cut the step of a batch.
        --stats_.calls;  // advance() counts the call again
        advance(*y[i], eps_dot[i], dt, hint ? hint[i] : nullptr);
        continue;
      }
      pending_.push_back({i, h, g});
      pending_y_.push_back(y[i]);
    }
    // cvode-bdf: points that are exactly a group's last call stay in it, whatever their step,
    // so that CVODE goes on with its order and steps instead of restarting at order 1.
    int keep = -1;
    if (batch_kind() == BatchKind::bdf)
      for (std::size_t g = 0; g < kGroups && keep < 0; ++g)
        if (groups_[g].engine && groups_[g].engine->continues(pending_y_.data(), pending_y_.size()))
          keep = static_cast<int>(g);
    for (const Pending& q : pending_)
      groups_[static_cast<std::size_t>(keep >= 0 ? keep : q.group)].add(y[q.i], eps_dot[q.i], hint ? hint[q.i] : nullptr, q.h);
    for (std::size_t g = 0; g < kGroups; ++g) solve_group(g, dt, batch_hint);
  }

 protected:
  // The batch's points in groups by their own step (the hint carried from their last call):
  // group 0 wants the whole call (h >= dt, or unknown), group g a step in [dt 2^-g, dt 2^(1-g)).
  // Each group is one SUNDIALS solve; group 0 starts from one step of dt (or the batch's hint
  // when no point has one), group g from dt 2^-g, a step every point of it accepts, so that a
  // transient point does not set the step of all (worst-point error control) and a settled point
  // takes one step per call. Points below the last group go alone.
  static constexpr std::size_t kGroups = 4;
  struct Group {
    std::vector<State1D*> y;
    std::vector<double> rate, h_point;
    std::vector<PointHint*> hint;
    double h_min = 0.0;
    std::unique_ptr<BatchEngine> engine;
    void clear() {
      y.clear();
      rate.clear();
      hint.clear();
      h_min = 0.0;
    }
    void add(State1D* s, double r, PointHint* h, double hl) {
      y.push_back(s);
      rate.push_back(r);
      hint.push_back(h);
      if (hl > 0.0) h_min = h_min > 0.0 ? std::min(h_min, hl) : hl;
    }
  };
  // arkode-erk uses groups 0 and 1 only: below dt / 2 its points are limited by stability, where
  // equal steps for a group cost more steps and a larger error than each point's own controller
  // (docs/perf/point.md).
  static constexpr std::size_t kGroupsExplicit = 2;
  static int group_of(double h, double dt, std::size_t groups) noexcept {
    if (h <= 0.0 || h >= dt) return 0;
    const int g = static_cast<int>(std::ceil(std::log2(dt / h) - 1e-12));
    return g < static_cast<int>(groups) ? std::max(g, 1) : -1;
  }
  void solve_group(std::size_t g, double dt, PointHint* batch_hint) {
    Group& G = groups_[g];
    if (G.y.empty()) return;
    if (!G.engine) G.engine = make_batch_engine(batch_kind(), std::string(name()), model_, opts_);
    double h = g > 0 ? dt / static_cast<double>(1u << g) : G.h_min > 0.0 ? G.h_min : (batch_hint ? batch_hint->h_last : 0.0);
    G.h_point.resize(G.y.size());
    G.engine->solve(G.y.data(), G.rate.data(), G.y.size(), dt, h, G.h_point.data(), stats_);
    tangent_ = model_.modulus(*G.y.back());
    if (batch_hint && g == 0) batch_hint->h_last = h;
    // CVODE's points all get the batch's next step (it restarts at order 1 every call): kept
    // within the groups, so that they stay batched.
    const double h_floor = batch_kind() == BatchKind::bdf ? dt / static_cast<double>(1u << (kGroups - 1)) : 0.0;
    for (std::size_t k = 0; k < G.y.size(); ++k)
      if (G.hint[k]) G.hint[k]->h_last = std::max(G.h_point[k], h_floor);
  }
  Group groups_[kGroups];
  struct Pending {
    std::size_t i;  // the point's index in the call
    double h;       // its own step (hint)
    int group;
  };
  std::vector<Pending> pending_;     // the batched points of a call, in order
  std::vector<State1D*> pending_y_;  // their states

  // True when no flow is expected to switch on or off within the step: the flows active at the
  // start are those active at the end of the elastic trial, and the transformation cannot reach
  // n = 1 within |eps_dot| dt. (A heuristic that sorts the points; it never changes a result's
  // accuracy, only which solve integrates the point.)
  bool smooth(const State1D& y, double eps_dot, double dt) const noexcept {
    const Thresholds th = model_.thresholds_for(eps_dot);
    State1D e = y;
    e.stress += model_.modulus(y) * eps_dot * dt;
    const bool tr0 = model_.flow_tr(y, th).lambda > 0.0, tr1 = model_.flow_tr(e, th).lambda > 0.0;
    const bool p0 = model_.flow_p(y, th).lambda > 0.0, p1 = model_.flow_p(e, th).lambda > 0.0;
    if (tr0 != tr1 || p0 != p1) return false;
    return !(tr0 && std::abs(y.eps_tr) + std::abs(eps_dot) * dt >= model_.params().eps_m);
  }
  virtual BatchKind batch_kind() const noexcept = 0;

  // One call's integration from w over dt (restarts at the roots); throws SolverError.
  State1D integrate(const State1D& w, double dt, double h0) {
    w.store(N_VGetArrayPointer(y_.get()));
    set_roots(opts_.rootfinding);
    reinit(0.0, h0, dt);
    int restarts = 0;
    double t = 0.0;
    for (;;) {
      const int flag = evolve(dt, t);
      guard_.rethrow_if_any();
      collect();
      if (flag < 0) sundials::check(flag, family(), std::string(name()), evolve_name(), t);
      if (flag != root_flag() || t >= dt) break;
      // Restart at the switch: the right-hand side changes its form here.
      double* v = N_VGetArrayPointer(y_.get());
      State1D s = State1D::unpack(v);
      snap_saturation(model_, s);
      s.store(v);
      if (++restarts >= kMaxRestarts) set_roots(false);
      reinit(t, 0.0, dt);
    }
    State1D out = State1D::unpack(N_VGetArrayPointer(y_.get()));
    snap_saturation(model_, out);
    require_finite(out, name(), t);
    return out;
  }
  // The rescue of a call whose SUNDIALS Newton failed (the call is counted in
  // stats().not_converged, point_not_converged in summary.json): again from its start with the
  // globalised stage solver (StageNls: the return map's solution as Newton's initial iterate and
  // a line search; arkode-dirk, cvode-bdf); in fixed-step mode (ARKODE, where a failed step
  // cannot shrink) then with the step halved, up to kMaxHalvings times (fixed_step / 2^10); last
  // (arkode-dirk, cvode-bdf) relaxed(). The first failure is thrown when that is spent; the call
  // after it starts with SUNDIALS' Newton and the case's step again.
  static constexpr int kMaxHalvings = 10;
  State1D rescue(const State1D& w, double dt, double h0, bool fixed) {
    ++stats_.not_converged;
    struct Restore {
      SundialsBase& s;
      bool glob;
      ~Restore() {
        if (glob) s.set_globalised(false);
        if (s.opts_.fixed_step > 0.0) s.set_fixed_step(s.opts_.fixed_step);
      }
    } restore{*this, has_globalisation() && set_globalised(true)};
    if (restore.glob) {
      try {
        return integrate(w, dt, h0);
      } catch (const SolverError&) {
        if (!fixed) return relaxed(w, dt);
      }
    }
    double h = opts_.fixed_step;
    for (int k = 1; k <= kMaxHalvings; ++k) {
      h *= 0.5;
      set_fixed_step(h);
      try {
        return integrate(w, dt, 0.0);
      } catch (const SolverError&) {
        if (k == kMaxHalvings && !restore.glob) throw;  // no relaxed() without a stage solver
      }
    }
    set_fixed_step(opts_.fixed_step);
    return relaxed(w, dt);
  }
  // The last resort of the rescue: a call that starts far off the slow manifold of a stiff flow
  // (stiff_mol.toml at z_scale 0.01: F_tr = 0.64 MPa with Z1 = 1 kPa, lambda_tr = 2.6e11 1/s, 1e-5
  // below eps_m) has no stage solution below the kink it reaches within ~1e-16 s (at |eps_tr| =
  // eps_m the rates jump to zero), so no step the controller can take converges. One
  // backward-Euler step of the return map over dt / 2^kRelaxShift (which caps at eps_m as the
  // return map does) carries the point onto the manifold or through the kink; the method
  // integrates the rest of the call with the globalised stage solver.
  static constexpr int kRelaxShift = 10;
  State1D relaxed(const State1D& w, double dt) {
    if (!relax_) relax_ = make_point_integrator("return-map", model_, opts_);
    const double h = std::ldexp(dt, -kRelaxShift);
    State1D s = w;
    relax_->advance(s, eps_dot_, h);
    return integrate(s, dt - h, 0.0);
  }
  // Switches the stage solver between SUNDIALS' Newton (false) and StageNls (true); integrators
  // without one (arkode-erk) return false.
  virtual bool has_globalisation() const noexcept { return false; }
  virtual bool set_globalised(bool) { return false; }
  // SUNDIALS' Newton, owned here so that a rescued call can switch back to it (the same solver
  // ARKODE and CVODE make themselves when none is attached).
  SUNNonlinearSolver own_newton() {
    newton_ = NonlinSol(SUNNonlinSol_Newton(y_.get(), ctx_.get()));
    if (!newton_) throw SolverError(std::string(name()), "SUNNonlinSol_Newton", -1, "SUN_ERR_MEM", 0.0);
    return newton_.get();
  }
  // The stage solver to attach: StageNls (made on first use) or SUNDIALS' Newton.
  SUNNonlinearSolver stage_solver(bool globalised, StageOwner owner) {
    if (globalised && !stage_nls_) stage_nls_ = std::make_unique<StageNls>(ctx_.get(), owner, model_, opts_, eps_dot_);
    globalised_ = globalised;
    return globalised ? stage_nls_->get() : newton_.get();
  }
  // Sets ARKODE's fixed step; false for CVODE (no fixed-step mode).
  virtual bool set_fixed_step(double h) = 0;

  static int rhs(sunrealtype, N_Vector y, N_Vector ydot, void* user) {
    auto* self = static_cast<SundialsBase*>(user);
    return self->guard_([&] {
      const State1D s = State1D::unpack(N_VGetArrayPointer(y));
      State1D d;
      self->model_.rates(s, self->eps_dot_, d);
      if (!finite(d)) return 1;  // recoverable: the solver retries with a smaller step
      d.store(N_VGetArrayPointer(ydot));
      return 0;
    });
  }

  static int jac(sunrealtype, N_Vector y, N_Vector, SUNMatrix J, void* user, N_Vector, N_Vector,
                 N_Vector) {
    auto* self = static_cast<SundialsBase*>(user);
    return self->guard_([&] {
      const State1D s = State1D::unpack(N_VGetArrayPointer(y));
      Jacobian6 a;
      self->model_.jacobian(s, self->eps_dot_, a);
      for (sunindextype j = 0; j < State1D::size; ++j) {
        double* col = SUNDenseMatrix_Column(J, j);
        for (sunindextype i = 0; i < State1D::size; ++i) {
          const double v = a[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)];
          if (!std::isfinite(v)) return 1;
          col[i] = v;
        }
      }
      return 0;
    });
  }

  static int roots_fn(sunrealtype, N_Vector y, sunrealtype* g, void* user) {
    auto* self = static_cast<SundialsBase*>(user);
    return self->guard_([&] {
      const State1D s = State1D::unpack(N_VGetArrayPointer(y));
      const Model1D& m = self->model_;
      const Thresholds th = m.thresholds_for(self->eps_dot_);
      const auto& ph = m.physics();
      g[0] = ph.transformation ? m.F_tr(s, th) : 1.0;
      g[1] = ph.plasticity ? m.F_p(s, th) : 1.0;
      g[2] = ph.transformation ? std::abs(s.eps_tr) - m.params().eps_m : 1.0;
      return 0;
    });
  }

  void check(int flag, const char* fn) const {
    if (flag < 0) sundials::check(flag, family(), std::string(name()), fn, 0.0);
  }
  void set_roots(bool on) {
    if (on == roots_on_) return;
    root_init(on ? kRoots : 0);
    roots_on_ = on;
  }

  virtual void reinit(double t0, double h0, double tstop) = 0;
  virtual int evolve(double tout, double& t) = 0;
  virtual void collect() = 0;  // add the solver counters of the last segment to stats_
  virtual void root_init(int n) = 0;
  virtual Family family() const noexcept = 0;  // the flag-name table of its SUNDIALS calls
  virtual const char* evolve_name() const noexcept = 0;
  virtual int root_flag() const noexcept = 0;

  // Solver counters are cumulative since the last ReInit (ARKStepReset keeps them): stats_
  // receives the differences.
  struct Counters {
    long nst = 0, nfe = 0, nje = 0, nni = 0, nls = 0, netf = 0, ncf = 0;
  };
  void add_delta(const Counters& now) {
    stats_.steps += now.nst - base_.nst;
    stats_.rhs_evals += now.nfe - base_.nfe;
    stats_.jac_evals += now.nje - base_.nje;
    stats_.nonlin_iters += now.nni - base_.nni;
    stats_.lin_setups += now.nls - base_.nls;
    stats_.error_test_fails += now.netf - base_.netf;
    stats_.conv_fails += now.ncf - base_.ncf;
    base_ = now;
  }
  Counters base_;
  bool started_ = false;  // ARKStep/ERKStep: ReInit once, then Reset (keeps counters)

  PointIntegratorOptions opts_;
  Context ctx_;
  NVector y_, atol_;
  // After the context and vectors they use (destroyed before them); the integrator memories of
  // the derived classes, which refer to them, are destroyed first.
  NonlinSol newton_;
  std::unique_ptr<StageNls> stage_nls_;
  std::unique_ptr<PointIntegrator> relax_;  // relaxed(): the return map
  bool globalised_ = false;
  CallbackGuard guard_;
  double eps_dot_ = 0.0;
  double tangent_ = 0.0;
  double last_step_ = 0.0;
  bool roots_on_ = false;
};

// --------------------------------------------------------------------------------------------

class ArkodeDirk final : public SundialsBase {
 public:
  ArkodeDirk(const Model1D& m, const PointIntegratorOptions& o) : SundialsBase(m, o) {
    mem_ = ArkMem(ARKStepCreate(nullptr, rhs, 0.0, y_.get(), ctx_.get()));
    if (!mem_) throw SolverError("arkode-dirk", "ARKStepCreate", -1, "ARK_MEM_NULL", 0.0);
    void* a = mem_.get();
    check(ARKStepSetUserData(a, this), "ARKStepSetUserData");
    check(ARKStepSVtolerances(a, opts_.rtol, atol_.get()), "ARKStepSVtolerances");
    A_ = Matrix(SUNDenseMatrix(State1D::size, State1D::size, ctx_.get()));
    sundials::use_small_dense_ops(A_.get());
    LS_ = LinSol(sundials::small_dense_solver(y_.get(), A_.get(), ctx_.get()));
    if (!A_ || !LS_) throw SolverError("arkode-dirk", "small_dense_solver", -1, "SUN_ERR_MEM", 0.0);
    check(ARKStepSetLinearSolver(a, LS_.get(), A_.get()), "ARKStepSetLinearSolver");
    check(ARKStepSetJacFn(a, jac), "ARKStepSetJacFn");
    configure_arkstep(a, opts_, [this](int f, const char* fn) { check(f, fn); });
    // A fixed step cannot shrink after a Newton failure: let Newton iterate to convergence.
    if (opts_.fixed_step > 0.0)
      check(ARKStepSetMaxNonlinIters(a, std::max(opts_.max_iters, 3)), "ARKStepSetMaxNonlinIters");
    check(ARKStepSetNonlinearSolver(a, own_newton()), "ARKStepSetNonlinearSolver");
  }
  std::string_view name() const noexcept override { return "arkode-dirk"; }
  BatchKind batch_kind() const noexcept override { return BatchKind::dirk; }
  bool has_globalisation() const noexcept override { return true; }
  bool set_fixed_step(double h) override {
    check(ARKStepSetFixedStep(mem_.get(), h), "ARKStepSetFixedStep");
    return true;
  }

 private:
  void reinit(double t0, double h0, double tstop) override {
    void* a = mem_.get();
    if (started_) check(ARKStepReset(a, t0, y_.get()), "ARKStepReset");
    else check(ARKStepReInit(a, nullptr, rhs, t0, y_.get()), "ARKStepReInit");
    if (!started_) base_ = {};
    started_ = true;
    if (opts_.fixed_step <= 0.0) check(ARKStepSetInitStep(a, h0), "ARKStepSetInitStep");
    check(ARKStepSetStopTime(a, tstop), "ARKStepSetStopTime");
  }
  int evolve(double tout, double& t) override {
    const int flag = ARKStepEvolve(mem_.get(), tout, y_.get(), &t, ARK_NORMAL);
    if (globalised_) stage_nls_->rethrow_if_any();
    return flag;
  }
  void collect() override {
    void* a = mem_.get();
    long nst = 0, nfe = 0, nfi = 0, nje = 0, nni = 0, nls = 0, netf = 0, ncf = 0;
    ARKStepGetNumSteps(a, &nst);
    ARKStepGetNumRhsEvals(a, &nfe, &nfi);
    ARKStepGetNumJacEvals(a, &nje);
    ARKStepGetNumNonlinSolvIters(a, &nni);
    ARKStepGetNumLinSolvSetups(a, &nls);
    ARKStepGetNumErrTestFails(a, &netf);
    ARKStepGetNumNonlinSolvConvFails(a, &ncf);
    add_delta(Counters{nst, nfe + nfi, nje, nni, nls, netf, ncf});
    double h = 0.0;
    if (ARKStepGetCurrentStep(a, &h) == ARK_SUCCESS && h > 0.0) last_step_ = h;
  }
  void root_init(int n) override {
    check(ARKStepRootInit(mem_.get(), n, n > 0 ? roots_fn : nullptr), "ARKStepRootInit");
    if (n > 0) check(ARKStepSetNoInactiveRootWarn(mem_.get()), "ARKStepSetNoInactiveRootWarn");
  }
  Family family() const noexcept override { return Family::arkstep; }
  const char* evolve_name() const noexcept override { return "ARKStepEvolve"; }
  int root_flag() const noexcept override { return ARK_ROOT_RETURN; }

  bool set_globalised(bool on) override {
    check(ARKStepSetNonlinearSolver(mem_.get(), stage_solver(on, StageOwner::arkstep)), "ARKStepSetNonlinearSolver");
    return true;
  }

  ArkMem mem_;
  Matrix A_;
  LinSol LS_;
};

class ArkodeErk final : public SundialsBase {
 public:
  ArkodeErk(const Model1D& m, const PointIntegratorOptions& o) : SundialsBase(m, o) {
    mem_ = ErkMem(ERKStepCreate(rhs, 0.0, y_.get(), ctx_.get()));
    if (!mem_) throw SolverError("arkode-erk", "ERKStepCreate", -1, "ARK_MEM_NULL", 0.0);
    void* a = mem_.get();
    check(ERKStepSetUserData(a, this), "ERKStepSetUserData");
    check(ERKStepSVtolerances(a, opts_.rtol, atol_.get()), "ERKStepSVtolerances");
    configure_erkstep(a, opts_, [this](int f, const char* fn) { check(f, fn); });
  }
  std::string_view name() const noexcept override { return "arkode-erk"; }
  BatchKind batch_kind() const noexcept override { return BatchKind::erk; }
  bool set_fixed_step(double h) override {
    check(ERKStepSetFixedStep(mem_.get(), h), "ERKStepSetFixedStep");
    return true;
  }

 private:
  void reinit(double t0, double h0, double tstop) override {
    void* a = mem_.get();
    if (started_) check(ERKStepReset(a, t0, y_.get()), "ERKStepReset");
    else check(ERKStepReInit(a, rhs, t0, y_.get()), "ERKStepReInit");
    if (!started_) base_ = {};
    started_ = true;
    if (opts_.fixed_step <= 0.0) check(ERKStepSetInitStep(a, h0), "ERKStepSetInitStep");
    check(ERKStepSetStopTime(a, tstop), "ERKStepSetStopTime");
  }
  int evolve(double tout, double& t) override {
    return ERKStepEvolve(mem_.get(), tout, y_.get(), &t, ARK_NORMAL);
  }
  void collect() override {
    void* a = mem_.get();
    long nst = 0, nfe = 0, netf = 0;
    ERKStepGetNumSteps(a, &nst);
    ERKStepGetNumRhsEvals(a, &nfe);
    ERKStepGetNumErrTestFails(a, &netf);
    add_delta(Counters{nst, nfe, 0, 0, 0, netf, 0});
    double h = 0.0;
    if (ERKStepGetCurrentStep(a, &h) == ARK_SUCCESS && h > 0.0) last_step_ = h;
  }
  void root_init(int n) override {
    check(ERKStepRootInit(mem_.get(), n, n > 0 ? roots_fn : nullptr), "ERKStepRootInit");
    if (n > 0) check(ERKStepSetNoInactiveRootWarn(mem_.get()), "ERKStepSetNoInactiveRootWarn");
  }
  Family family() const noexcept override { return Family::erkstep; }
  const char* evolve_name() const noexcept override { return "ERKStepEvolve"; }
  int root_flag() const noexcept override { return ARK_ROOT_RETURN; }

  ErkMem mem_;
};

// CVODE has no fixed-step mode: opts.fixed_step is ignored here (documented in docs/model.md).
class CvodeBdf final : public SundialsBase {
 public:
  CvodeBdf(const Model1D& m, const PointIntegratorOptions& o) : SundialsBase(m, o) {
    mem_ = CvMem(CVodeCreate(CV_BDF, ctx_.get()));
    if (!mem_) throw SolverError("cvode-bdf", "CVodeCreate", -1, "CV_MEM_NULL", 0.0);
    void* c = mem_.get();
    check(CVodeInit(c, rhs, 0.0, y_.get()), "CVodeInit");
    check(CVodeSetUserData(c, this), "CVodeSetUserData");
    check(CVodeSVtolerances(c, opts_.rtol, atol_.get()), "CVodeSVtolerances");
    A_ = Matrix(SUNDenseMatrix(State1D::size, State1D::size, ctx_.get()));
    sundials::use_small_dense_ops(A_.get());
    LS_ = LinSol(sundials::small_dense_solver(y_.get(), A_.get(), ctx_.get()));
    if (!A_ || !LS_) throw SolverError("cvode-bdf", "small_dense_solver", -1, "SUN_ERR_MEM", 0.0);
    check(CVodeSetLinearSolver(c, LS_.get(), A_.get()), "CVodeSetLinearSolver");
    check(CVodeSetJacFn(c, jac), "CVodeSetJacFn");
    if (opts_.order > 0) check(CVodeSetMaxOrd(c, std::min(opts_.order, 5)), "CVodeSetMaxOrd");
    check(CVodeSetMaxNumSteps(c, opts_.max_steps), "CVodeSetMaxNumSteps");
    check(CVodeSetErrFile(c, nullptr), "CVodeSetErrFile");
    check(CVodeSetNonlinearSolver(c, own_newton()), "CVodeSetNonlinearSolver");
  }
  std::string_view name() const noexcept override { return "cvode-bdf"; }
  BatchKind batch_kind() const noexcept override { return BatchKind::bdf; }
  bool set_fixed_step(double) override { return false; }
  bool has_globalisation() const noexcept override { return true; }
  bool set_globalised(bool on) override {
    check(CVodeSetNonlinearSolver(mem_.get(), stage_solver(on, StageOwner::cvode)), "CVodeSetNonlinearSolver");
    return true;
  }

 private:
  void reinit(double t0, double h0, double tstop) override {
    void* c = mem_.get();
    check(CVodeReInit(c, t0, y_.get()), "CVodeReInit");  // zeroes the counters
    base_ = {};
    check(CVodeSetInitStep(c, h0), "CVodeSetInitStep");
    check(CVodeSetStopTime(c, tstop), "CVodeSetStopTime");
  }
  int evolve(double tout, double& t) override {
    const int flag = CVode(mem_.get(), tout, y_.get(), &t, CV_NORMAL);
    if (globalised_) stage_nls_->rethrow_if_any();
    return flag;
  }
  void collect() override {
    void* c = mem_.get();
    long nst = 0, nfe = 0, nje = 0, nni = 0, nls = 0, netf = 0, ncf = 0;
    CVodeGetNumSteps(c, &nst);
    CVodeGetNumRhsEvals(c, &nfe);
    CVodeGetNumJacEvals(c, &nje);
    CVodeGetNumNonlinSolvIters(c, &nni);
    CVodeGetNumLinSolvSetups(c, &nls);
    CVodeGetNumErrTestFails(c, &netf);
    CVodeGetNumNonlinSolvConvFails(c, &ncf);
    add_delta(Counters{nst, nfe, nje, nni, nls, netf, ncf});
    double h = 0.0;
    if (CVodeGetCurrentStep(c, &h) == CV_SUCCESS && h > 0.0) last_step_ = h;
  }
  void root_init(int n) override {
    check(CVodeRootInit(mem_.get(), n, n > 0 ? roots_fn : nullptr), "CVodeRootInit");
    if (n > 0) check(CVodeSetNoInactiveRootWarn(mem_.get()), "CVodeSetNoInactiveRootWarn");
  }
  Family family() const noexcept override { return Family::cvode; }
  const char* evolve_name() const noexcept override { return "CVode"; }
  int root_flag() const noexcept override { return CV_ROOT_RETURN; }

  CvMem mem_;
  Matrix A_;
  LinSol LS_;
};

}  // namespace

std::unique_ptr<PointIntegrator> make_arkode_dirk(const Model1D& m,
                                                  const PointIntegratorOptions& o) {
  return std::make_unique<ArkodeDirk>(m, o);
}
std::unique_ptr<PointIntegrator> make_arkode_erk(const Model1D& m,
                                                 const PointIntegratorOptions& o) {
  return std::make_unique<ArkodeErk>(m, o);
}
std::unique_ptr<PointIntegrator> make_cvode_bdf(const Model1D& m,
                                                const PointIntegratorOptions& o) {
  return std::make_unique<CvodeBdf>(m, o);
}

}  // namespace smawave::detail
