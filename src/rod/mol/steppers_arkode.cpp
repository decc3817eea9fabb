// The ARKODE steppers of the MOL rod (see steppers.hpp): erk (ERKStep, explicit adaptive), imex
// (ARKStep, wave explicit, relaxation implicit), mri (MRIStep, wave slow, relaxation fast).
#include "stepper_base.hpp"

namespace smawave::mol {

namespace {

// ---------------------------------------------------------------------------------------------
class Erk final : public Base {
 public:
  Erk(RodSystem& sys, SUNContext ctx, N_Vector y0) : Base(sys, ctx) {
    mem_ = sundials::ErkMem(check_ptr(ERKStepCreate(rhs_cb<&RodSystem::rhs_full>, 0.0, y0, ctx),
                               "mol-erk", "ERKStepCreate"));
    void* m = mem_.get();
    ck(ERKStepSetErrFile(m, nullptr), Family::erkstep, "ERKStepSetErrFile", 0.0);
    ck(ERKStepSetUserData(m, &cb_), Family::erkstep, "ERKStepSetUserData", 0.0);
    ck(ERKStepSVtolerances(m, rtol_, atol_), Family::erkstep, "ERKStepSVtolerances", 0.0);
    ck(ERKStepSetStabilityFn(m, stability_cb, &cb_), Family::erkstep, "ERKStepSetStabilityFn", 0.0);
    ck(ERKStepSetOrder(m, order_ > 0 ? order_ : 5), Family::erkstep, "ERKStepSetOrder", 0.0);
    watch(m, ERKStepGetNumSteps, ERKStepGetLastStep);
    printer(m, ERKStepPrintAllStats);
  }
  void reset(double t, N_Vector y) override {
    ck(ERKStepReset(mem_.get(), t, y), Family::erkstep, "ERKStepReset", t);
  }
  void evolve(double tout, double tstop, N_Vector y) override {
    static constexpr Api api{Family::erkstep, ERKStepGetNumSteps, ERKStepSetStopTime,
                             ERKStepSetMaxNumSteps, ERKStepEvolve, "ERKStepEvolve"};
    evolve_with(api, mem_.get(), tout, tstop, y);
  }
  void stats(std::map<std::string, double>& s) const override {
    void* m = mem_.get();
    long v = 0, w = 0;
    ERKStepGetNumSteps(m, &v); s["steps"] = double(v);
    ERKStepGetNumStepAttempts(m, &v); s["step_attempts"] = double(v);
    ERKStepGetNumExpSteps(m, &v); s["steps_stability_limited"] = double(v);
    ERKStepGetNumAccSteps(m, &w); s["steps_accuracy_limited"] = double(w);
    ERKStepGetNumRhsEvals(m, &v); s["rhs_explicit"] = double(v); s["rhs_implicit"] = 0;
    ERKStepGetNumErrTestFails(m, &v); s["err_test_fails"] = double(v);
    s["nonlin_iters"] = 0; s["lin_iters"] = 0; s["nonlin_conv_fails"] = 0; s["lin_conv_fails"] = 0;
  }

 private:
  sundials::ErkMem mem_;
};

// ---------------------------------------------------------------------------------------------
class Imex final : public Base {
 public:
  Imex(RodSystem& sys, SUNContext ctx, N_Vector y0)
      : Base(sys, ctx),
        ls_(check_ptr(make_block_linear_solver(ctx), "mol-imex", "SUNLinSolNewEmpty")) {
    mem_ = sundials::ArkMem(check_ptr(ARKStepCreate(rhs_cb<&RodSystem::rhs_wave>,
                                             rhs_cb<&RodSystem::rhs_relax>, 0.0, y0, ctx),
                               "mol-imex", "ARKStepCreate"));
    void* m = mem_.get();
    const auto F = Family::arkstep;
    ck(ARKStepSetErrFile(m, nullptr), F, "ARKStepSetErrFile", 0.0);
    ck(ARKStepSetUserData(m, &cb_), F, "ARKStepSetUserData", 0.0);
    ck(ARKStepSVtolerances(m, rtol_, atol_), F, "ARKStepSVtolerances", 0.0);
    if (CellNewton::applies(sys)) {
      // Block-diagonal relaxation: the cell-local Newton started from each cell's return map
      // (cell_newton.hpp) instead of SUNDIALS' Newton with the block linear solve.
      ck(ARKStepSetNonlinearSolver(m, cell_newton(ctx, StageOwner::arkstep)), F, "ARKStepSetNonlinearSolver", 0.0);
      ck(ARKStepSetDeduceImplicitRhs(m, SUNTRUE), F, "ARKStepSetDeduceImplicitRhs", 0.0);
    } else {
      ck(ARKStepSetLinearSolver(m, ls_.get(), nullptr), F, "ARKStepSetLinearSolver", 0.0);
      ck(ARKStepSetPreconditioner(m, block_psetup, block_psolve), F, "ARKStepSetPreconditioner", 0.0);
    }
    ck(ARKStepSetStabilityFn(m, stability_cb, &cb_), F, "ARKStepSetStabilityFn", 0.0);
    // Order 4 by default with ARK4(3)7L[2]SA (Kennedy & Carpenter 2019) rather than ARKODE's
    // ARK4(3)6L[2]SA: on stiff_mol 947 against 2258 steps at Z / 100 and 424 against 588 at
    // Table 2 (docs/perf/mol.md); solver.mol_order picks ARKODE's default table of that order.
    if (order_ > 0)
      ck(ARKStepSetOrder(m, order_), F, "ARKStepSetOrder", 0.0);
    else
      ck(ARKStepSetTableNum(m, ARKODE_ARK437L2SA_DIRK_7_3_4, ARKODE_ARK437L2SA_ERK_7_3_4), F,
         "ARKStepSetTableNum", 0.0);
    // The I controller (ARKODE adaptivity method 2, h_new from the current error alone) instead of
    // the PID: every cell's flow onset is a kink that the error test resolves, and the PID's
    // memory of those errors keeps the step small for several steps after each; on
    // stiff_transformation (1000 cells) 9 824 against 17 174 steps at Z1 / 1000 and 4 215
    // against 4 936 at Table 2 (docs/perf/mol.md).
    ck(ARKStepSetAdaptivityMethod(m, 2, SUNTRUE, SUNFALSE, nullptr), F, "ARKStepSetAdaptivityMethod", 0.0);
    if (!inelastic_) ck(ARKStepSetLinear(m, 0), F, "ARKStepSetLinear", 0.0);  // relax part is 0
    // The power-law overstress <F/Z>^n is strongly nonlinear when Z is small: allow Newton more
    // iterations and the step more convergence failures than ARKODE's defaults (3 and 10).
    ck(ARKStepSetMaxNonlinIters(m, 8), F, "ARKStepSetMaxNonlinIters", 0.0);
    ck(ARKStepSetMaxConvFails(m, 50), F, "ARKStepSetMaxConvFails", 0.0);
    // Newton starts from the variable-order extrapolation of the previous step's dense output
    // instead of the last value: 25 % fewer Newton iterations on Fig. 10 (docs/perf/mol.md).
    ck(ARKStepSetPredictorMethod(m, 2), F, "ARKStepSetPredictorMethod", 0.0);
    watch(m, ARKStepGetNumSteps, ARKStepGetLastStep);
    printer(m, ARKStepPrintAllStats);
  }
  void reset(double t, N_Vector y) override {
    ck(ARKStepReset(mem_.get(), t, y), Family::arkstep, "ARKStepReset", t);
  }
  void evolve(double tout, double tstop, N_Vector y) override {
    static constexpr Api api{Family::arkstep, ARKStepGetNumSteps, ARKStepSetStopTime,
                             ARKStepSetMaxNumSteps, ARKStepEvolve, "ARKStepEvolve"};
    evolve_with(api, mem_.get(), tout, tstop, y);
  }
  void stats(std::map<std::string, double>& s) const override {
    void* m = mem_.get();
    long v = 0, w = 0;
    ARKStepGetNumSteps(m, &v); s["steps"] = double(v);
    ARKStepGetNumStepAttempts(m, &v); s["step_attempts"] = double(v);
    ARKStepGetNumExpSteps(m, &v); s["steps_stability_limited"] = double(v);
    ARKStepGetNumAccSteps(m, &w); s["steps_accuracy_limited"] = double(w);
    ARKStepGetNumRhsEvals(m, &v, &w); s["rhs_explicit"] = double(v); s["rhs_implicit"] = double(w);
    implicit_stats(m, bs_, s);
    if (cn_) cn_->stats(s);
  }

 private:
  sundials::LinSol ls_;  // outlives mem_ (and Base's cell Newton outlives both)
  sundials::ArkMem mem_;
};

// ---------------------------------------------------------------------------------------------
// The zero explicit part of mri's inner stepper (see Mri).
int rhs_zero(realtype, N_Vector, N_Vector ydot, void*) {
  N_VConst(0.0, ydot);
  return 0;
}

class Mri final : public Base {
 public:
  Mri(RodSystem& sys, SUNContext ctx, N_Vector y0)
      : Base(sys, ctx),
        ls_(check_ptr(make_block_linear_solver(ctx), "mol-mri", "SUNLinSolNewEmpty")) {
    const auto F = Family::arkstep;
    // MRIStep forces the inner ARKStep with the slow tendencies; ARKStep adds that forcing to its
    // explicit part if it has one and to its implicit part otherwise, where the cell Newton (which
    // solves the relaxation alone) would not see it. With the cell Newton the inner stepper is
    // therefore an ImEx ARK whose explicit part is zero: the forcing (a polynomial in t) is taken
    // explicitly and the implicit stages are the relaxation alone, as in imex (docs/mol.md).
    const bool cell = CellNewton::applies(sys);
    inner_ = sundials::ArkMem(check_ptr(ARKStepCreate(cell ? rhs_zero : nullptr, rhs_cb<&RodSystem::rhs_relax>, 0.0, y0, ctx),
                                 "mol-mri", "ARKStepCreate"));
    void* in = inner_.get();
    ck(ARKStepSetErrFile(in, nullptr), F, "ARKStepSetErrFile", 0.0);
    ck(ARKStepSetUserData(in, &cb_), F, "ARKStepSetUserData", 0.0);
    ck(ARKStepSVtolerances(in, rtol_, atol_), F, "ARKStepSVtolerances", 0.0);
    if (cell) {
      ck(ARKStepSetNonlinearSolver(in, cell_newton(ctx, StageOwner::arkstep)), F, "ARKStepSetNonlinearSolver", 0.0);
      ck(ARKStepSetDeduceImplicitRhs(in, SUNTRUE), F, "ARKStepSetDeduceImplicitRhs", 0.0);
    } else {
      ck(ARKStepSetLinearSolver(in, ls_.get(), nullptr), F, "ARKStepSetLinearSolver", 0.0);
      ck(ARKStepSetPreconditioner(in, block_psetup, block_psolve), F, "ARKStepSetPreconditioner", 0.0);
    }
    ck(ARKStepSetOrder(in, order_ > 0 ? order_ : 3), F, "ARKStepSetOrder", 0.0);
    ck(ARKStepSetMaxNumSteps(in, budget_), F, "ARKStepSetMaxNumSteps", 0.0);
    if (!inelastic_) ck(ARKStepSetLinear(in, 0), F, "ARKStepSetLinear", 0.0);
    ck(ARKStepSetMaxNonlinIters(in, 8), F, "ARKStepSetMaxNonlinIters", 0.0);
    ck(ARKStepSetMaxConvFails(in, 50), F, "ARKStepSetMaxConvFails", 0.0);
    MRIStepInnerStepper st = nullptr;
    ck(ARKStepCreateMRIStepInnerStepper(in, &st), F, "ARKStepCreateMRIStepInnerStepper", 0.0);
    stepper_ = sundials::InnerStepper(st);
    const auto M = Family::mristep;
    mri_ = sundials::MriMem(check_ptr(MRIStepCreate(rhs_cb<&RodSystem::rhs_wave>, nullptr, 0.0, y0, st, ctx),
                               "mol-mri", "MRIStepCreate"));
    void* m = mri_.get();
    ck(MRIStepSetErrFile(m, nullptr), M, "MRIStepSetErrFile", 0.0);
    ck(MRIStepSetUserData(m, &cb_), M, "MRIStepSetUserData", 0.0);
    ck(MRIStepSVtolerances(m, rtol_, atol_), M, "MRIStepSVtolerances", 0.0);
    ck(MRIStepSetFixedStep(m, sys.stable_step()), M, "MRIStepSetFixedStep", 0.0);
    watch(m, MRIStepGetNumSteps, MRIStepGetLastStep);
    printer(m, MRIStepPrintAllStats);
  }
  void reset(double t, N_Vector y) override {
    ck(MRIStepReset(mri_.get(), t, y), Family::mristep, "MRIStepReset", t);
  }
  void evolve(double tout, double tstop, N_Vector y) override {
    static constexpr Api api{Family::mristep, MRIStepGetNumSteps, MRIStepSetStopTime,
                             MRIStepSetMaxNumSteps, MRIStepEvolve, "MRIStepEvolve"};
    evolve_with(api, mri_.get(), tout, tstop, y);
  }
  void stats(std::map<std::string, double>& s) const override {
    void* m = mri_.get();
    void* in = inner_.get();
    long v = 0, w = 0;
    MRIStepGetNumSteps(m, &v); s["steps"] = double(v); s["slow_steps"] = double(v);
    MRIStepGetNumRhsEvals(m, &v, &w); s["rhs_explicit"] = double(v);
    ARKStepGetNumSteps(in, &v); s["fast_steps"] = double(v);
    ARKStepGetNumStepAttempts(in, &v); s["step_attempts"] = double(v);
    ARKStepGetNumRhsEvals(in, &v, &w); s["rhs_implicit"] = double(w);
    implicit_stats(in, bs_, s);
    if (cn_) cn_->stats(s);
    s["slow_step_s"] = sys_.stable_step();
  }

 private:
  sundials::LinSol ls_;                        // outlives inner_
  sundials::ArkMem inner_;                        // outlives stepper_ and mri_
  sundials::InnerStepper stepper_;         // outlives mri_
  sundials::MriMem mri_;
};
}  // namespace

std::unique_ptr<Stepper> make_erk(RodSystem& sys, SUNContext ctx, N_Vector y0) {
  return std::make_unique<Erk>(sys, ctx, y0);
}
std::unique_ptr<Stepper> make_imex(RodSystem& sys, SUNContext ctx, N_Vector y0) {
  return std::make_unique<Imex>(sys, ctx, y0);
}
std::unique_ptr<Stepper> make_mri(RodSystem& sys, SUNContext ctx, N_Vector y0) {
  return std::make_unique<Mri>(sys, ctx, y0);
}

}  // namespace smawave::mol
