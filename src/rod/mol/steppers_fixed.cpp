// The fixed-step steppers of the MOL rod (see steppers.hpp and ssp.hpp): ssp, split and local,
// one SSP Runge-Kutta step at a time through ERKStep.
#include <algorithm>

#include "smawave/point/integrator.hpp"
#include "ssp.hpp"
#include "stepper_base.hpp"

namespace smawave::mol {

// ssp and split (ssp.hpp): one fixed step at a time, h = C_ssp rod.cfl dx / c_max(y).
class SspButcher {
 public:
  explicit SspButcher(SspTable t)
      : t_(std::move(t)),
        B_(check_ptr(ARKodeButcherTable_Create(t_.stages, t_.order, 0, t_.c.data(), t_.A.data(),
                                               t_.b.data(), nullptr),
                     "mol", "ARKodeButcherTable_Create")) {}
  operator ARKodeButcherTable() const noexcept { return B_.get(); }
  const SspTable& table() const noexcept { return t_; }

 private:
  SspTable t_;
  sundials::ButcherTable B_;
};


template <bool StepEnd>
int relax_stage_cb(realtype t, N_Vector y, void* ud);

class FixedStep final : public Base {
 public:
  FixedStep(RodSystem& sys, SUNContext ctx, N_Vector y0, Mode mode)
      : Base(sys, ctx),
        split_(mode == Mode::split), local_(mode == Mode::local && sys.layout().inelastic()),
        split_limit_(split_ ? split_cfl_limit(sys.scene()) : 0.0),
        table_(ssp_table(resolve_ssp_table(sys.scene()))), ycur_(fast_vector(sys.layout().size(), ctx)),
        yprev_(fast_vector(sys.layout().size(), ctx)) {
    const Scene& sc = sys.scene();
    // split with material.rate_source = "local" is refused at load (io::load_case).
    if (split_ && sc.material.rate_source == RateSource::local)
      throw InternalError("mol split: the scene's rate source was not checked (io::load_case refuses \"local\")");
    N_VScale(1.0, y0, ycur_);
    const auto F = Family::erkstep;
    const bool wave_only = mode != Mode::ssp;
    mem_ = sundials::ErkMem(check_ptr(ERKStepCreate(wave_only ? rhs_cb<&RodSystem::rhs_wave> : rhs_cb<&RodSystem::rhs_full>,
                                             0.0, y0, ctx),
                               "mol-" + name_, "ERKStepCreate"));
    void* m = mem_.get();
    printer(m, ERKStepPrintAllStats);
    ck(ERKStepSetErrFile(m, nullptr), F, "ERKStepSetErrFile", 0.0);
    ck(ERKStepSetUserData(m, &cb_), F, "ERKStepSetUserData", 0.0);
    ck(ERKStepSetFixedStep(m, step_size()), F, "ERKStepSetFixedStep", 0.0);  // before the table:
    ck(ERKStepSetTable(m, table_), F, "ERKStepSetTable", 0.0);  // it has no embedding
    if (split_ || local_) point_ = make_point_integrator(sc.solver.point_integrator, sys.model(), sc.solver.point);
    if (local_) {
      // The stage values only feed the fluxes of the next stage: their Newton iterations stop at
      // 1e-6 (fewer iterations, the same waves; docs/perf/mol.md); the step's result keeps
      // solver.iter_tol.
      PointIntegratorOptions o = sc.solver.point;
      o.iter_tol = std::max(o.iter_tol, kStageIterTol);
      point_stage_ = make_point_integrator(sc.solver.point_integrator, sys.model(), o);
    }
    if (local_) {
      cb_.fixed = this;
      ck(ERKStepSetPostprocessStageFn(m, relax_stage_cb<false>), F, "ERKStepSetPostprocessStageFn", 0.0);
      ck(ERKStepSetPostprocessStepFn(m, relax_stage_cb<true>), F, "ERKStepSetPostprocessStepFn", 0.0);
    }
  }
  // local: the stage value y at time t of the current step, cell by cell: the point integrator
  // advances the cell's state at the start of the step (yprev_) over t - t_ with the strain
  // increment of the stage; elastic trials are exact and cost one test.
  //
  // A stage whose time repeats an earlier stage time of the same step (SSPRK(10,4): c = 1/3,
  // 1/2, 2/3 and 1 come twice) is not solved again: its strain increment differs from the
  // earlier one by O(h^2) (two approximations of the same strain), so each relaxed cell takes
  // the earlier stage's relaxed state with the stress moved along the return map's consistent
  // tangent, sigma = sigma_j + E_t (de - de_j), an O(h^4) error in a stage value (the step's
  // result is always solved in full: step_end).
  void relax_stage(double t, double* y, bool step_end) {
    const double dt = t - t_;
    if (!(dt > 0.0)) return;
    const Model1D& model = sys_.model();
    const Layout& lay = sys_.layout();
    const bool end = step_end;
    const int N = lay.cells;
    int slot = -1;
    bool reuse = false;
    if (!end) {
      for (std::size_t k = 0; k < cache_dt_.size(); ++k)
        if (std::abs(dt - cache_dt_[k]) <= 1e-9 * dt) { slot = static_cast<int>(k); reuse = true; }
      if (!reuse && cache_dt_.size() < kCacheSlots) {
        slot = static_cast<int>(cache_dt_.size());
        cache_dt_.push_back(dt);
        const std::size_t n = static_cast<std::size_t>(N) * kCacheSlots;
        if (cache_state_.size() != n) {
          cache_state_.resize(n);
          cache_de_.resize(n);
          cache_tan_.resize(n);
          cache_has_.resize(n);
        }
        std::fill_n(cache_has_.begin() + static_cast<long>(slot) * N, N, 0);
      }
    }
    const std::size_t base = slot >= 0 ? static_cast<std::size_t>(slot) * N : 0;
    double dis = 0.0, hyp = 0.0;
    for (int i = 0; i < N; ++i) {
      const State1D& s0 = s0_[i];
      const double de = sys_.strain(y, i) - eps0_[i];
      if (reuse && cache_has_[base + i]) {
        State1D st = cache_state_[base + i];
        st.stress += cache_tan_[base + i] * (de - cache_de_[base + i]);
        sys_.set_cell_state(y, i, st);
        ++relax_reused_;
        continue;
      }
      const double rate = de / dt;
      State1D st = s0;
      double E = 0.0;
      if (model.elastic_step(st, rate, dt, E)) {
        // The wave part has left sigma_n + E(n_n) de and the internal variables of the step
        // start in the stage, unless an earlier stage of this step relaxed the cell.
        if (touched_[i]) sys_.set_cell_state(y, i, st);
        continue;
      }
      st = s0;
      PointIntegrator& pi = end ? *point_ : *point_stage_;
      pi.advance(st, rate, dt);
      if (slot >= 0 && !reuse) {
        cache_state_[base + i] = st;
        cache_de_[base + i] = de;
        cache_tan_[base + i] = pi.tangent();
        cache_has_[base + i] = 1;
      }
      touched_[i] = 1;
      ++relax_cells_;
      if (end) {
        dis += model.dissipation_rate(s0, rate) + model.dissipation_rate(st, rate);
        hyp += model.hypoelastic_power(s0, rate) + model.hypoelastic_power(st, rate);
      }
      sys_.set_cell_state(y, i, st);
    }
    if (end) {
      const double* y0 = yprev_.data();
      const double w = 0.5 * dt * sys_.scene().rod.area * sys_.dx();
      y[lay.iW() + 1] = y0[lay.iW() + 1] + w * dis;
      y[lay.iW() + 2] = y0[lay.iW() + 2] + w * hyp;
    }
    sys_.relax_evals += relax_cells_ - relax_counted_;
    relax_counted_ = relax_cells_;
  }
  bool interpolates() const override { return true; }
  void reset(double t, N_Vector y) override {
    t_ = t;
    N_VScale(1.0, y, ycur_);
  }
  void evolve(double tout, double tstop, N_Vector y) override {
    const double tiny = 1e-12 * std::max(std::abs(tstop), sys_.scene().output.end_time);
    while (t_ < tout - tiny) {
      N_VScale(1.0, ycur_, yprev_);
      tprev_ = t_;
      double h = step_size();
      const bool last = t_ + h * (1.0 + 1e-9) >= tstop;
      if (last) h = tstop - t_;
      if (steps_ >= budget_)
        throw SolverError("mol-" + name_, "step loop", ARK_TOO_MUCH_WORK, "ARK_TOO_MUCH_WORK", t_,
                          budget_detail(steps_) + ", last step " + std::to_string(h) + " s");
      if (split_) relax(h / 2);
      h_now_ = h;
      if (local_) start_step();
      wave_step(h);
      if (split_) relax(h / 2);
      t_ = last ? tstop : t_ + h;
      ++steps_;
      h_last_ = h;
      progress(cb_, t_, steps_, h_last_);
    }
    if (t_ - tout <= tiny) {
      N_VScale(1.0, ycur_, y);
    } else {  // tprev_ < tout < t_
      const double w = (tout - tprev_) / (t_ - tprev_);
      N_VLinearSum(1.0 - w, yprev_, w, ycur_, y);
    }
  }
  void stats(std::map<std::string, double>& s) const override {
    long v = 0;
    ERKStepGetNumRhsEvals(mem_.get(), &v);
    s["steps"] = double(steps_); s["step_attempts"] = double(steps_);
    s["steps_stability_limited"] = double(steps_); s["steps_accuracy_limited"] = 0;
    s["rhs_explicit"] = double(v); s["rhs_implicit"] = 0; s["err_test_fails"] = 0;
    s["nonlin_iters"] = 0; s["lin_iters"] = 0; s["nonlin_conv_fails"] = 0; s["lin_conv_fails"] = 0;
    s["cfl_number"] = table_.table().ssp_coefficient * sys_.cfl();
    if (split_) s["steps_split_limited"] = double(split_limited_);
    s["ssp_stages"] = table_.table().stages;
    s["last_step_s"] = h_last_;
    if (point_ && relax_cells_ > 0) {
      PointStats p = point_->stats();
      if (point_stage_) p += point_stage_->stats();
      s["relax_cells"] = double(relax_cells_);
      s["nonlin_iters"] = double(p.nonlin_iters);
      s["relax_point_steps"] = double(p.steps);
      s["relax_not_converged"] = double(p.not_converged);
      s["relax_reused"] = double(relax_reused_);
    }
  }

 private:
  // The SSP step C_ssp rod.cfl dx / c_max; split's split_limit_ dx / c_max (below the SSP step,
  // split_cfl_limit) while the last relaxation found flowing cells (its splitting error grows with
  // the time between two relaxations, not with the stiffness: docs/mol.md, "split on flowing
  // material").
  double step_size() {
    const double c = sys_.current_max_speed(ycur_.data());
    if (flowing_ && split_limit_ > 0.0) {
      ++split_limited_;
      return split_limit_ * sys_.dx() / c;
    }
    return table_.table().ssp_coefficient * sys_.cfl() * sys_.dx() / c;
  }
  void wave_step(double h) {
    void* m = mem_.get();
    const auto F = Family::erkstep;
    ck(ERKStepReset(m, t_, ycur_), F, "ERKStepReset", t_);
    ck(ERKStepSetFixedStep(m, h), F, "ERKStepSetFixedStep", t_);
    double tret = t_;
    const int flag = ERKStepEvolve(m, t_ + h, ycur_, &tret, ARK_ONE_STEP);
    ck(flag, F, "ERKStepEvolve", tret,
       flag == ARK_UNREC_RHSFUNC_ERR || flag == ARK_RHSFUNC_FAIL
           ? "the right-hand side became non-finite (an unstable step)" +
                 std::string(split_ ? "" : ": the constitutive relaxation is stiff for an explicit "
                                           "method; use mol_integrator = \"split\", \"imex\" or \"bdf\"")
           : std::string{});
  }
  // Relaxation of every inelastic cell over dt at fixed total strain (zero strain rate), with
  // the dissipated and hypoelastic energies by the trapezoidal rule.
  void relax(double dt) {
    const Model1D& model = sys_.model();
    const Layout& lay = sys_.layout();
    if (!lay.inelastic()) return;  // an elastic scene has no relaxation and no D, H slots
    double* y = ycur_.data();
    double dis = 0.0, hyp = 0.0;
    flowing_ = false;
    for (int i = 0; i < lay.cells; ++i) {
      State1D st = sys_.cell_state(y, i);
      if (model.elastic(st, 0.0)) continue;
      flowing_ = true;
      const State1D s0 = st;
      point_->advance(st, 0.0, dt);
      sys_.set_cell_state(y, i, st);
      dis += model.dissipation_rate(s0, 0.0) + model.dissipation_rate(st, 0.0);
      hyp += model.hypoelastic_power(s0, 0.0) + model.hypoelastic_power(st, 0.0);
      ++relax_cells_;
    }
    const double w = 0.5 * dt * sys_.scene().rod.area * sys_.dx();
    y[lay.iW() + 1] += w * dis;
    y[lay.iW() + 2] += w * hyp;
    sys_.relax_evals += relax_cells_ - relax_counted_;
    relax_counted_ = relax_cells_;
  }

  // local: the cells' states and strains at the start of the step, and which cells a stage of
  // this step has relaxed.
  void start_step() {
    const int N = sys_.layout().cells;
    s0_.resize(static_cast<std::size_t>(N));
    eps0_.resize(s0_.size());
    touched_.assign(s0_.size(), 0);
    cache_dt_.clear();
    const double* y0 = ycur_.data();
    for (int i = 0; i < N; ++i) {
      s0_[i] = sys_.cell_state(y0, i);
      eps0_[i] = sys_.strain(y0, i);
    }
  }

  bool split_, local_;
  double split_limit_;      // split: split_cfl_limit(scene), 0 = no limit
  bool flowing_ = false;    // split: the last relaxation found a flowing cell
  long split_limited_ = 0;  // split: steps limited by solver.mol_split_cfl
  double h_now_ = 0.0;
  std::vector<State1D> s0_;
  std::vector<double> eps0_;
  std::vector<unsigned char> touched_;
  // Relaxed stage states of this step by stage time (see relax_stage), kCacheSlots x cells.
  static constexpr std::size_t kCacheSlots = 12;
  std::vector<double> cache_dt_, cache_de_, cache_tan_;
  std::vector<State1D> cache_state_;
  std::vector<unsigned char> cache_has_;
  long relax_reused_ = 0;
  SspButcher table_;
  sundials::NVector ycur_, yprev_;
  sundials::ErkMem mem_;
  std::unique_ptr<PointIntegrator> point_, point_stage_;  // the step's result, the stages (local)
  static constexpr double kStageIterTol = 1e-6;
  double t_ = 0.0, tprev_ = 0.0, h_last_ = 0.0;
  long steps_ = 0, relax_cells_ = 0, relax_counted_ = 0;
};

template <bool StepEnd>
int relax_stage_cb(realtype t, N_Vector y, void* ud) {
  auto* c = static_cast<Callback*>(ud);
  return c->guard([&] {
    c->fixed->relax_stage(t, N_VGetArrayPointer(y), StepEnd);
    return 0;
  });
}
std::unique_ptr<Stepper> make_fixed_step(RodSystem& sys, SUNContext ctx, N_Vector y0, Mode mode) {
  return std::make_unique<FixedStep>(sys, ctx, y0, mode);
}

}  // namespace smawave::mol
