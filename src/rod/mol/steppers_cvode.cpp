// The CVODE stepper of the MOL rod (see steppers.hpp): bdf.
#include <cvode/cvode_ls.h>
#include <sunlinsol/sunlinsol_spgmr.h>

#include "stepper_base.hpp"

namespace smawave::mol {

namespace {

// ---------------------------------------------------------------------------------------------
class Bdf final : public Base {
 public:
  Bdf(RodSystem& sys, SUNContext ctx, N_Vector y0) : Base(sys, ctx) {
    const auto C = Family::cvode;
    ls_ = sundials::LinSol(check_ptr(SUNLinSol_SPGMR(y0, inelastic_ ? SUN_PREC_LEFT : SUN_PREC_NONE, 10, ctx),
                                 "mol-bdf", "SUNLinSol_SPGMR"));
    mem_ = sundials::CvMem(check_ptr(CVodeCreate(CV_BDF, ctx), "mol-bdf", "CVodeCreate"));
    void* m = mem_.get();
    ck(CVodeSetErrFile(m, nullptr), C, "CVodeSetErrFile", 0.0);
    ck(CVodeInit(m, rhs_cb<&RodSystem::rhs_full>, 0.0, y0), C, "CVodeInit", 0.0);
    ck(CVodeSetUserData(m, &cb_), C, "CVodeSetUserData", 0.0);
    ck(CVodeSVtolerances(m, rtol_, atol_), C, "CVodeSVtolerances", 0.0);
    if (CellNewton::applies(sys)) {
      ck(CVodeSetNonlinearSolver(m, cell_newton(ctx, StageOwner::cvode)), C, "CVodeSetNonlinearSolver", 0.0);
    } else {
      ck(CVodeSetLinearSolver(m, ls_.get(), nullptr), C, "CVodeSetLinearSolver", 0.0);
      if (inelastic_) ck(CVodeSetPreconditioner(m, block_psetup, block_psolve), C, "CVodeSetPreconditioner", 0.0);
    }
    if (order_ > 0) ck(CVodeSetMaxOrd(m, order_), C, "CVodeSetMaxOrd", 0.0);
    ck(CVodeSetMaxNonlinIters(m, 8), C, "CVodeSetMaxNonlinIters", 0.0);
    ck(CVodeSetMaxConvFails(m, 50), C, "CVodeSetMaxConvFails", 0.0);
    watch(m, CVodeGetNumSteps, CVodeGetLastStep);
    printer(m, CVodePrintAllStats);
  }
  void reset(double t, N_Vector y) override {
    ck(CVodeReInit(mem_.get(), t, y), Family::cvode, "CVodeReInit", t);
  }
  void evolve(double tout, double tstop, N_Vector y) override {
    static constexpr Api api{Family::cvode, CVodeGetNumSteps, CVodeSetStopTime,
                             CVodeSetMaxNumSteps, CVode, "CVode"};
    evolve_with(api, mem_.get(), tout, tstop, y);
  }
  void stats(std::map<std::string, double>& s) const override {
    void* m = mem_.get();
    long v = 0;
    CVodeGetNumSteps(m, &v); s["steps"] = double(v);
    CVodeGetNumRhsEvals(m, &v); s["rhs_explicit"] = 0; s["rhs_implicit"] = double(v);
    CVodeGetNumLinRhsEvals(m, &v); s["rhs_jtimes"] = double(v);
    CVodeGetNumErrTestFails(m, &v); s["err_test_fails"] = double(v);
    CVodeGetNumNonlinSolvIters(m, &v); s["nonlin_iters"] = double(v);
    CVodeGetNumNonlinSolvConvFails(m, &v); s["nonlin_conv_fails"] = double(v);
    CVodeGetNumLinIters(m, &v); s["lin_iters"] = double(v);
    CVodeGetNumLinConvFails(m, &v); s["lin_conv_fails"] = double(v);
    CVodeGetNumLinSolvSetups(m, &v); s["lin_setups"] = double(v);
    CVodeGetNumPrecEvals(m, &v); s["prec_evals"] = double(v);
    CVodeGetNumPrecSolves(m, &v); s["prec_solves"] = double(v);
    s["step_attempts"] = s["steps"] + s["err_test_fails"] + s["nonlin_conv_fails"];
    s["block_setups"] = double(bs_.setups);
    if (cn_) cn_->stats(s);
  }

 private:
  sundials::LinSol ls_;  // outlives mem_ (and Base's cell Newton outlives both)
  sundials::CvMem mem_;
};
}  // namespace

std::unique_ptr<Stepper> make_bdf(RodSystem& sys, SUNContext ctx, N_Vector y0) {
  return std::make_unique<Bdf>(sys, ctx, y0);
}

}  // namespace smawave::mol
