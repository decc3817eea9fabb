// The four MOL integrators (see steppers.hpp). Every SUNDIALS flag goes through check(); every
// callback catches, stores the exception and returns -1 (or 1 for a recoverable non-finite
// right-hand side), and the exception is rethrown after the SUNDIALS call returns.
#include "steppers.hpp"

#include "smawave/core/progress.hpp"

#include <arkode/arkode_arkstep.h>
#include <arkode/arkode_erkstep.h>
#include <arkode/arkode_mristep.h>
#include <cvode/cvode.h>
#include <cvode/cvode_ls.h>
#include <sunlinsol/sunlinsol_spgmr.h>


#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>

#include "block_solver.hpp"
#include "cell_newton.hpp"
#include "smawave/point/integrator.hpp"
#include "ssp.hpp"

namespace smawave::mol {

namespace {

static_assert(ARK_NORMAL == 1 && CV_NORMAL == 1 && ARK_TOO_MUCH_WORK == CV_TOO_MUCH_WORK,
              "evolve_with() passes one itask and tests one flag for ARKODE and CVODE");

class FixedStep;

struct Callback {
  RodSystem* sys = nullptr;
  BlockSolver* bs = nullptr;
  FixedStep* fixed = nullptr;  // the owner, for the stage/step post-processing of "local"
  std::exception_ptr err;
  // Progress on a terminal: the error-controlled integrators report from rhs_cb (so that one
  // long SUNDIALS call shows progress too) through their step counters.
  bool tty = false;
  long calls = 0;
  void* mem = nullptr;
  int (*get_steps)(void*, long*) = nullptr;
  int (*get_last)(void*, double*) = nullptr;
  const char* name = "";
  std::chrono::steady_clock::time_point shown = std::chrono::steady_clock::now();
};

// Simulated time, steps and step size on a terminal (smawave::progress: rate-limited, off
// unless the command line turned it on).
void progress(Callback& c, double t, long steps, double h) noexcept {
  if (!c.tty) return;
  progress::report(c.name, t, c.sys->scene().output.end_time, steps, h);
}

bool all_finite(const double* v, long n) noexcept {
  // NaN or inf poisons the sums; four of them, so the adds do not wait on each other.
  double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
  long i = 0;
  for (; i + 4 <= n; i += 4) {
    s0 += v[i] * 0.0;
    s1 += v[i + 1] * 0.0;
    s2 += v[i + 2] * 0.0;
    s3 += v[i + 3] * 0.0;
  }
  for (; i < n; ++i) s0 += v[i] * 0.0;
  return (s0 + s1) + (s2 + s3) == 0.0;
}

template <void (RodSystem::*F)(double, const double*, double*)>
int rhs_cb(realtype t, N_Vector y, N_Vector ydot, void* ud) {
  auto* c = static_cast<Callback*>(ud);
  try {
    (c->sys->*F)(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
    if (c->tty && c->get_steps && (++c->calls & 1023) == 0) {
      long n = 0;
      double h = 0.0;
      c->get_steps(c->mem, &n);
      c->get_last(c->mem, &h);
      progress(*c, t, n, h);
    }
    return all_finite(N_VGetArrayPointer(ydot), N_VGetLength(ydot)) ? 0 : 1;
  } catch (...) {
    c->err = std::current_exception();
    return -1;
  }
}

int stability_cb(N_Vector, realtype, realtype* hstab, void* ud) {
  *hstab = static_cast<Callback*>(ud)->sys->stable_step();
  return 0;
}

int block_psetup(realtype t, N_Vector y, N_Vector, booleantype jok, booleantype* jcur, realtype gamma,
              void* ud) {
  auto* c = static_cast<Callback*>(ud);
  try {
    bool ok;
    if (jok) { ok = c->bs->refactor(gamma); *jcur = SUNFALSE; }
    else { ok = c->bs->setup(t, N_VGetArrayPointer(y), gamma); *jcur = SUNTRUE; }
    return ok ? 0 : 1;
  } catch (...) {
    c->err = std::current_exception();
    return -1;
  }
}

int block_psolve(realtype, N_Vector, N_Vector, N_Vector r, N_Vector z, realtype, realtype, int,
              void* ud) {
  auto* c = static_cast<Callback*>(ud);
  N_VScale(1.0, r, z);
  c->bs->solve(N_VGetArrayPointer(z));
  ++c->bs->solves;
  return 0;
}

// Statistics of an implicit ARKStep memory (imex, and the fast stepper of mri).
void implicit_stats(void* m, const BlockSolver& bs, std::map<std::string, double>& s) {
  // A getter that fails (no linear solver under the cell Newton) reports 0, not the last value.
  auto get = [m](int (*f)(void*, long*)) {
    long v = 0;
    return f(m, &v) == ARK_SUCCESS ? double(v) : 0.0;
  };
  s["err_test_fails"] = get(ARKStepGetNumErrTestFails);
  s["nonlin_iters"] = get(ARKStepGetNumNonlinSolvIters);
  s["nonlin_conv_fails"] = get(ARKStepGetNumNonlinSolvConvFails);
  s["lin_iters"] = get(ARKStepGetNumLinIters);
  s["lin_conv_fails"] = get(ARKStepGetNumLinConvFails);
  s["lin_setups"] = get(ARKStepGetNumLinSolvSetups);
  s["block_setups"] = double(bs.setups);
  s["block_solves"] = double(bs.solves);
}

// Shared pieces: tolerances, the callback data, the step budget, and the evolve loop.
class Base : public Stepper {
 protected:
  Base(RodSystem& sys, SUNContext ctx, std::string name)
      : sys_(sys), name_(std::move(name)), atol_(sys.layout().size(), ctx), bs_(sys) {
    sys.fill_atol(atol_.data());
    cb_.sys = &sys;
    cb_.bs = &bs_;
    rtol_ = sys.scene().solver.rtol;
    budget_ = step_budget(sys);
    inelastic_ = sys.layout().inelastic();
    order_ = sys.scene().solver.mol_order;
    cb_.tty = progress::enabled();
    cb_.name = name_.c_str();
  }
  std::string print_stats(bool csv) const override {
    if (!print_ || !print_mem_) return {};
    char* buf = nullptr;
    std::size_t len = 0;
    FILE* f = ::open_memstream(&buf, &len);
    if (!f) return {};
    const int flag = print_(print_mem_, f, csv ? SUN_OUTPUTFORMAT_CSV : SUN_OUTPUTFORMAT_TABLE);
    std::fclose(f);
    std::string out = flag == 0 && buf ? std::string(buf, len) : std::string{};
    std::free(buf);
    return out;
  }
  // The SUNDIALS printer of the integrator's memory.
  void printer(void* mem, int (*print)(void*, FILE*, SUNOutputFormat)) {
    print_mem_ = mem;
    print_ = print;
  }
  // The counters that rhs_cb reports progress from.
  void watch(void* mem, int (*get_steps)(void*, long*), int (*get_last)(void*, double*)) {
    cb_.mem = mem;
    cb_.get_steps = get_steps;
    cb_.get_last = get_last;
  }
  // imex and bdf: the cell-local nonlinear solver of their stages (cell_newton.hpp), owned here
  // so that it outlives the derived class's integrator memory.
  SUNNonlinearSolver cell_newton(SUNContext ctx, StageOwner owner) {
    cn_ = std::make_unique<CellNewton>(sys_, owner);
    nls_ = std::make_unique<TaskLocalNls>(ctx, *cn_);
    return nls_->get();
  }
  std::string solver_diagnosis() const { return cn_ ? cn_->last_failure() : std::string{}; }
  void rethrow() {
    if (cn_) cn_->rethrow_if_any();
    if (cb_.err) {
      auto e = cb_.err;
      cb_.err = nullptr;
      std::rethrow_exception(e);
    }
  }
  // Calls a SUNDIALS function that returns a flag; rethrows a callback's exception first.
  int ck(int flag, Family fam, const char* fn, double t, const std::string& detail = {}) {
    if (flag < 0) rethrow();
    return check(flag, fam, "mol-" + name_, fn, t, detail);
  }
  long remaining(long used) const { return std::max(1L, budget_ - used); }
  // One SUNDIALS family's evolve call with the step budget and tstop (the same for all four).
  struct Api {
    Family fam;
    int (*get_steps)(void*, long*);
    int (*set_stop)(void*, double);
    int (*set_max)(void*, long);
    int (*evolve)(void*, double, N_Vector, double*, int);
    const char* evolve_name;
  };
  void evolve_with(const Api& a, void* m, double tout, double tstop, N_Vector y) {
    long used = 0;
    ck(a.get_steps(m, &used), a.fam, "GetNumSteps", tout);
    ck(a.set_stop(m, tstop), a.fam, "SetStopTime", tout);
    ck(a.set_max(m, remaining(used)), a.fam, "SetMaxNumSteps", tout);
    double tret = 0.0;
    const int flag = a.evolve(m, tout, y, &tret, 1);  // ARK_NORMAL == CV_NORMAL == 1
    const bool budget = flag == ARK_TOO_MUCH_WORK;    // == CV_TOO_MUCH_WORK
    if (budget) a.get_steps(m, &used);
    std::string detail = budget ? budget_detail(used) : std::string{};
    if (flag == ARK_UNREC_RHSFUNC_ERR || flag == ARK_RHSFUNC_FAIL || flag == CV_RHSFUNC_FAIL ||
        flag == CV_UNREC_RHSFUNC_ERR)
      detail = "the right-hand side became non-finite (an unstable step)" +
               std::string(name_ == "erk" ? ": the constitutive relaxation is stiff for an explicit "
                                            "method; use mol_integrator = \"imex\" or \"bdf\""
                                          : "");
    if (flag < 0 && !solver_diagnosis().empty())
      detail += (detail.empty() ? "" : "; ") + std::string("last nonlinear-solver failure: ") + solver_diagnosis();
    ck(flag, a.fam, a.evolve_name, tret, detail);
  }
  std::string budget_detail(long used) const {
    std::map<std::string, double> st;
    stats(st);
    std::string s;
    for (const char* k : {"step_attempts", "rhs_explicit", "rhs_implicit", "err_test_fails",
                          "nonlin_iters", "nonlin_conv_fails", "lin_iters", "relax_cells"})
      if (auto it = st.find(k); it != st.end()) s += ", " + std::string(k) + " " + std::to_string(long(it->second));
    return "step budget " + std::to_string(budget_) + " (solver.mol_max_steps; 0 = 20 or 100 x the CFL step count " +
           std::to_string(long(std::ceil(sys_.scene().output.end_time / sys_.stable_step()))) +
           ") exhausted after " + std::to_string(used) + " steps" + s +
           (name_ == "erk" ? ": the constitutive relaxation is stiff for an explicit method; "
                             "use mol_integrator = \"imex\" or \"bdf\""
                           : "");
  }

  RodSystem& sys_;
  std::string name_;
  Vector atol_;
  BlockSolver bs_;
  Callback cb_;
  double rtol_ = 1e-6;
  long budget_ = 0;
  void* print_mem_ = nullptr;
  int (*print_)(void*, FILE*, SUNOutputFormat) = nullptr;
  bool inelastic_ = false;
  int order_ = 0;
  std::unique_ptr<CellNewton> cn_;
  std::unique_ptr<TaskLocalNls> nls_;
};

// ---------------------------------------------------------------------------------------------
class Erk final : public Base {
 public:
  Erk(RodSystem& sys, SUNContext ctx, N_Vector y0) : Base(sys, ctx, "erk") {
    mem_ = ErkMemory(check_ptr(ERKStepCreate(rhs_cb<&RodSystem::rhs_full>, 0.0, y0, ctx),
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
  ErkMemory mem_;
};

// ---------------------------------------------------------------------------------------------
class Imex final : public Base {
 public:
  Imex(RodSystem& sys, SUNContext ctx, N_Vector y0)
      : Base(sys, ctx, "imex"),
        ls_(check_ptr(make_block_linear_solver(ctx), "mol-imex", "SUNLinSolNewEmpty")) {
    mem_ = ArkMemory(check_ptr(ARKStepCreate(rhs_cb<&RodSystem::rhs_wave>,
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
      ck(ARKStepSetLinearSolver(m, ls_, nullptr), F, "ARKStepSetLinearSolver", 0.0);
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
  LinearSolver ls_;  // outlives mem_ (and Base's cell Newton outlives both)
  ArkMemory mem_;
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
      : Base(sys, ctx, "mri"),
        ls_(check_ptr(make_block_linear_solver(ctx), "mol-mri", "SUNLinSolNewEmpty")) {
    const auto F = Family::arkstep;
    // MRIStep forces the inner ARKStep with the slow tendencies; ARKStep adds that forcing to its
    // explicit part if it has one and to its implicit part otherwise, where the cell Newton (which
    // solves the relaxation alone) would not see it. With the cell Newton the inner stepper is
    // therefore an ImEx ARK whose explicit part is zero: the forcing (a polynomial in t) is taken
    // explicitly and the implicit stages are the relaxation alone, as in imex (docs/mol.md).
    const bool cell = CellNewton::applies(sys);
    inner_ = ArkMemory(check_ptr(ARKStepCreate(cell ? rhs_zero : nullptr, rhs_cb<&RodSystem::rhs_relax>, 0.0, y0, ctx),
                                 "mol-mri", "ARKStepCreate"));
    void* in = inner_.get();
    ck(ARKStepSetErrFile(in, nullptr), F, "ARKStepSetErrFile", 0.0);
    ck(ARKStepSetUserData(in, &cb_), F, "ARKStepSetUserData", 0.0);
    ck(ARKStepSVtolerances(in, rtol_, atol_), F, "ARKStepSVtolerances", 0.0);
    if (cell) {
      ck(ARKStepSetNonlinearSolver(in, cell_newton(ctx, StageOwner::arkstep)), F, "ARKStepSetNonlinearSolver", 0.0);
      ck(ARKStepSetDeduceImplicitRhs(in, SUNTRUE), F, "ARKStepSetDeduceImplicitRhs", 0.0);
    } else {
      ck(ARKStepSetLinearSolver(in, ls_, nullptr), F, "ARKStepSetLinearSolver", 0.0);
      ck(ARKStepSetPreconditioner(in, block_psetup, block_psolve), F, "ARKStepSetPreconditioner", 0.0);
    }
    ck(ARKStepSetOrder(in, order_ > 0 ? order_ : 3), F, "ARKStepSetOrder", 0.0);
    ck(ARKStepSetMaxNumSteps(in, budget_), F, "ARKStepSetMaxNumSteps", 0.0);
    if (!inelastic_) ck(ARKStepSetLinear(in, 0), F, "ARKStepSetLinear", 0.0);
    ck(ARKStepSetMaxNonlinIters(in, 8), F, "ARKStepSetMaxNonlinIters", 0.0);
    ck(ARKStepSetMaxConvFails(in, 50), F, "ARKStepSetMaxConvFails", 0.0);
    MRIStepInnerStepper st = nullptr;
    ck(ARKStepCreateMRIStepInnerStepper(in, &st), F, "ARKStepCreateMRIStepInnerStepper", 0.0);
    stepper_ = std::make_unique<InnerStepper>(st);
    const auto M = Family::mristep;
    mri_ = MriMemory(check_ptr(MRIStepCreate(rhs_cb<&RodSystem::rhs_wave>, nullptr, 0.0, y0, st, ctx),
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
  LinearSolver ls_;                        // outlives inner_
  ArkMemory inner_;                        // outlives stepper_ and mri_
  std::unique_ptr<InnerStepper> stepper_;  // outlives mri_
  MriMemory mri_;
};

// ---------------------------------------------------------------------------------------------
class Bdf final : public Base {
 public:
  Bdf(RodSystem& sys, SUNContext ctx, N_Vector y0) : Base(sys, ctx, "bdf") {
    const auto C = Family::cvode;
    ls_ = LinearSolver(check_ptr(SUNLinSol_SPGMR(y0, inelastic_ ? SUN_PREC_LEFT : SUN_PREC_NONE, 10, ctx),
                                 "mol-bdf", "SUNLinSol_SPGMR"));
    mem_ = CvodeMemory(check_ptr(CVodeCreate(CV_BDF, ctx), "mol-bdf", "CVodeCreate"));
    void* m = mem_.get();
    ck(CVodeSetErrFile(m, nullptr), C, "CVodeSetErrFile", 0.0);
    ck(CVodeInit(m, rhs_cb<&RodSystem::rhs_full>, 0.0, y0), C, "CVodeInit", 0.0);
    ck(CVodeSetUserData(m, &cb_), C, "CVodeSetUserData", 0.0);
    ck(CVodeSVtolerances(m, rtol_, atol_), C, "CVodeSVtolerances", 0.0);
    if (CellNewton::applies(sys)) {
      ck(CVodeSetNonlinearSolver(m, cell_newton(ctx, StageOwner::cvode)), C, "CVodeSetNonlinearSolver", 0.0);
    } else {
      ck(CVodeSetLinearSolver(m, ls_, nullptr), C, "CVodeSetLinearSolver", 0.0);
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
  LinearSolver ls_;  // outlives mem_ (and Base's cell Newton outlives both)
  CvodeMemory mem_;
};

// ---------------------------------------------------------------------------------------------
// ssp and split (ssp.hpp): one fixed step at a time, h = C_ssp rod.cfl dx / c_max(y).
class ButcherTable {
 public:
  explicit ButcherTable(SspTable t) : t_(std::move(t)) {
    B_ = check_ptr(ARKodeButcherTable_Create(t_.stages, t_.order, 0, t_.c.data(), t_.A.data(),
                                             t_.b.data(), nullptr),
                   "mol", "ARKodeButcherTable_Create");
  }
  ~ButcherTable() { ARKodeButcherTable_Free(B_); }
  ButcherTable(const ButcherTable&) = delete;
  ButcherTable& operator=(const ButcherTable&) = delete;
  operator ARKodeButcherTable() const noexcept { return B_; }
  const SspTable& table() const noexcept { return t_; }

 private:
  SspTable t_;
  ARKodeButcherTable B_ = nullptr;
};

// ssp: explicit; split: Strang splitting with relaxation at fixed strain; local: every stage value
// (and the step's result) of an inelastic cell is re-computed by the point integrator from the
// cell's state at the start of the step and the strain increment of the stage.
enum class Mode { ssp, split, local };

template <bool StepEnd>
int relax_stage_cb(realtype t, N_Vector y, void* ud);

class FixedStep final : public Base {
 public:
  FixedStep(RodSystem& sys, SUNContext ctx, N_Vector y0, Mode mode)
      : Base(sys, ctx, mode == Mode::ssp ? "ssp" : mode == Mode::split ? "split" : "local"),
        split_(mode == Mode::split), local_(mode == Mode::local && sys.layout().inelastic()),
        table_(ssp_table(resolve_ssp_table(sys.scene().solver))), ycur_(sys.layout().size(), ctx),
        yprev_(sys.layout().size(), ctx) {
    const Scene& sc = sys.scene();
    if (split_ && sc.material.rate_source == RateSource::local)
      throw InputError(sc.source, "solver.mol_integrator", "split",
                       "the split relaxation runs at zero strain rate and needs material.rate_source = "
                       "\"nominal\" (use imex or bdf)");
    N_VScale(1.0, y0, ycur_);
    const auto F = Family::erkstep;
    const bool wave_only = mode != Mode::ssp;
    mem_ = ErkMemory(check_ptr(ERKStepCreate(wave_only ? rhs_cb<&RodSystem::rhs_wave> : rhs_cb<&RodSystem::rhs_full>,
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
  // The SSP step C_ssp rod.cfl dx / c_max; split's at most solver.mol_split_cfl dx / c_max while
  // the last relaxation found flowing cells (its splitting error grows with the time between two
  // relaxations, not with the stiffness: docs/mol.md, "split on flowing material").
  double step_size() {
    const double c = sys_.current_max_speed(ycur_.data());
    const double h = table_.table().ssp_coefficient * sys_.cfl() * sys_.dx() / c;
    const double split_cfl = sys_.scene().solver.mol_split_cfl;
    if (!(split_ && flowing_ && split_cfl > 0.0)) return h;
    const double hs = split_cfl * sys_.dx() / c;
    if (hs >= h) return h;
    ++split_limited_;
    return hs;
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
  ButcherTable table_;
  Vector ycur_, yprev_;
  ErkMemory mem_;
  std::unique_ptr<PointIntegrator> point_, point_stage_;  // the step's result, the stages (local)
  static constexpr double kStageIterTol = 1e-6;
  double t_ = 0.0, tprev_ = 0.0, h_last_ = 0.0;
  long steps_ = 0, relax_cells_ = 0, relax_counted_ = 0;
};

template <bool StepEnd>
int relax_stage_cb(realtype t, N_Vector y, void* ud) {
  auto* c = static_cast<Callback*>(ud);
  try {
    c->fixed->relax_stage(t, N_VGetArrayPointer(y), StepEnd);
    return 0;
  } catch (...) {
    c->err = std::current_exception();
    return -1;
  }
}

}  // namespace

long step_budget(const RodSystem& sys) {
  const long set = sys.scene().solver.mol_max_steps;
  if (set > 0) return set;
  double n = std::ceil(sys.scene().output.end_time / sys.stable_step());
  // The fixed-step integrators take n / C_ssp steps unless the moduli grow (split up to
  // n rod.cfl / mol_split_cfl while cells flow); the error-controlled ones legitimately take
  // 10-30 n at tight tolerances on a step load (docs/perf/mol.md).
  const auto& integ = sys.scene().solver.mol_integrator;
  const double split_cfl = sys.scene().solver.mol_split_cfl;
  if (integ == "split" && split_cfl > 0.0 && split_cfl < sys.cfl()) n *= sys.cfl() / split_cfl;
  const double factor = integ == "ssp" || integ == "split" || integ == "local" ? 20.0 : 100.0;
  return std::max(5000L, static_cast<long>(factor * n));
}

std::unique_ptr<Stepper> make_stepper(const std::string& name, RodSystem& sys, SUNContext ctx,
                                      N_Vector y0) {
  if (name == "erk") return std::make_unique<Erk>(sys, ctx, y0);
  if (name == "imex") return std::make_unique<Imex>(sys, ctx, y0);
  if (name == "mri") return std::make_unique<Mri>(sys, ctx, y0);
  if (name == "bdf") return std::make_unique<Bdf>(sys, ctx, y0);
  if (name == "ssp") return std::make_unique<FixedStep>(sys, ctx, y0, Mode::ssp);
  if (name == "split") return std::make_unique<FixedStep>(sys, ctx, y0, Mode::split);
  if (name == "local") return std::make_unique<FixedStep>(sys, ctx, y0, Mode::local);
  throw InputError(sys.scene().source, "solver.mol_integrator", name,
                   "unknown MOL integrator (known: erk, imex, mri, bdf, ssp, split, local)");
}

}  // namespace smawave::mol
