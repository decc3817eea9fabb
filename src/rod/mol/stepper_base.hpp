#pragma once
// The pieces every MOL stepper shares (private to src/rod/mol; the steppers are in
// steppers_arkode.cpp (erk, imex, mri), steppers_cvode.cpp (bdf) and steppers_fixed.cpp (ssp,
// split, local), their registry in steppers.cpp): the callback data, the right-hand-side,
// stability and preconditioner callbacks, and the Base class with tolerances, the step budget
// and the evolve loop. Every SUNDIALS flag goes through ck() (sundials::check); every callback
// runs its body through the CallbackGuard of its Callback (an exception is stored and -1
// returned; 1 for a recoverable non-finite right-hand side), and the exception is rethrown
// after the SUNDIALS call returns.
#include <arkode/arkode_arkstep.h>
#include <arkode/arkode_erkstep.h>
#include <arkode/arkode_mristep.h>
#include <cvode/cvode.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <string>

#include "block_solver.hpp"
#include "cell_newton.hpp"
#include "fast_nvector.hpp"
#include "smawave/core/progress.hpp"
#include "smawave/rod/registry.hpp"
#include "smawave/sundials/arkode.hpp"
#include "smawave/sundials/callback.hpp"
#include "smawave/sundials/check.hpp"
#include "smawave/sundials/cvode.hpp"
#include "smawave/sundials/owners.hpp"
#include "smawave/sundials/task_local_nls.hpp"
#include "steppers.hpp"

namespace smawave::mol {

using sundials::Family;
using sundials::check;
using sundials::check_ptr;

static_assert(ARK_NORMAL == 1 && CV_NORMAL == 1 && ARK_TOO_MUCH_WORK == CV_TOO_MUCH_WORK,
              "evolve_with() passes one itask and tests one flag for ARKODE and CVODE");

// ssp: explicit; split: Strang splitting with relaxation at fixed strain; local: every stage value
// (and the step's result) of an inelastic cell is re-computed by the point integrator from the
// cell's state at the start of the step and the strain increment of the stage.
enum class Mode { ssp, split, local };

// The steppers (one factory per family file).
std::unique_ptr<Stepper> make_erk(RodSystem& sys, SUNContext ctx, N_Vector y0);
std::unique_ptr<Stepper> make_imex(RodSystem& sys, SUNContext ctx, N_Vector y0);
std::unique_ptr<Stepper> make_mri(RodSystem& sys, SUNContext ctx, N_Vector y0);
std::unique_ptr<Stepper> make_bdf(RodSystem& sys, SUNContext ctx, N_Vector y0);
std::unique_ptr<Stepper> make_fixed_step(RodSystem& sys, SUNContext ctx, N_Vector y0, Mode mode);

class FixedStep;

struct Callback {
  RodSystem* sys = nullptr;
  BlockSolver* bs = nullptr;
  FixedStep* fixed = nullptr;  // the owner, for the stage/step post-processing of "local"
  sundials::CallbackGuard guard;  // no exception crosses into SUNDIALS (callback.hpp)
  // Progress on a terminal: the error-controlled integrators report from rhs_cb (so that one
  // long SUNDIALS call shows progress too) through their step counters.
  bool tty = false;
  long calls = 0;
  void* mem = nullptr;
  int (*get_steps)(void*, long*) = nullptr;
  int (*get_last)(void*, double*) = nullptr;
  const char* name = "";
};

// Simulated time, steps and step size on a terminal (smawave::progress: rate-limited, off
// unless the command line turned it on).
inline void progress(Callback& c, double t, long steps, double h) noexcept {
  if (!c.tty) return;
  progress::report(c.name, t, c.sys->scene().output.end_time, steps, h);
}

inline bool all_finite(const double* v, long n) noexcept {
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
inline int rhs_cb(realtype t, N_Vector y, N_Vector ydot, void* ud) {
  auto* c = static_cast<Callback*>(ud);
  return c->guard([&] {
    (c->sys->*F)(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
    if (c->tty && c->get_steps && (++c->calls & 1023) == 0) {
      long n = 0;
      double h = 0.0;
      c->get_steps(c->mem, &n);
      c->get_last(c->mem, &h);
      progress(*c, t, n, h);
    }
    return all_finite(N_VGetArrayPointer(ydot), N_VGetLength(ydot)) ? 0 : 1;
  });
}

inline int stability_cb(N_Vector, realtype, realtype* hstab, void* ud) {
  *hstab = static_cast<Callback*>(ud)->sys->stable_step();
  return 0;
}

inline int block_psetup(realtype t, N_Vector y, N_Vector, booleantype jok, booleantype* jcur, realtype gamma,
              void* ud) {
  auto* c = static_cast<Callback*>(ud);
  return c->guard([&] {
    bool ok;
    if (jok) { ok = c->bs->refactor(gamma); *jcur = SUNFALSE; }
    else { ok = c->bs->setup(t, N_VGetArrayPointer(y), gamma); *jcur = SUNTRUE; }
    return ok ? 0 : 1;
  });
}

inline int block_psolve(realtype, N_Vector, N_Vector, N_Vector r, N_Vector z, realtype, realtype, int,
              void* ud) {
  auto* c = static_cast<Callback*>(ud);
  N_VScale(1.0, r, z);
  c->bs->solve(N_VGetArrayPointer(z));
  ++c->bs->solves;
  return 0;
}

// Statistics of an implicit ARKStep memory (imex, and the fast stepper of mri).
inline void implicit_stats(void* m, const BlockSolver& bs, std::map<std::string, double>& s) {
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
  // The stepper of the scene's solver.mol_integrator: its name and traits from the registry.
  Base(RodSystem& sys, SUNContext ctx)
      : sys_(sys), name_(name_of(sys.scene().solver.mol_integrator)),
        explicit_(!mol_integrator_entry(sys.scene().solver.mol_integrator).traits.implicit), atol_(fast_vector(sys.layout().size(), ctx)), bs_(sys) {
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
    cb_.guard.rethrow_if_any();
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
               std::string(explicit_ ? ": the constitutive relaxation is stiff for an explicit "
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
           (explicit_ ? ": the constitutive relaxation is stiff for an explicit method; "
                             "use mol_integrator = \"imex\" or \"bdf\""
                           : "");
  }

  RodSystem& sys_;
  std::string name_;
  bool explicit_ = false;  // no implicit relaxation (erk, ssp): a stiff scene's failure says so
  sundials::NVector atol_;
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

}  // namespace smawave::mol
