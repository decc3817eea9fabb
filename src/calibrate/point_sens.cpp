// Forward sensitivities of the point ODE by CVODES (BDF, dense direct solver with Model1D's
// analytic Jacobian; the sensitivity right-hand sides by CVODES' centred difference quotients
// in the parameters, CV_STAGGERED corrector, sensitivities in the error test).
//
// The path is strain control eps(t) = rate t (the driven backbone's path). The right-hand side
// of the model is C^2 where a flow switches on (<F/Z>^n with n >= 3; C^0 for n = 1, still
// continuous, so the sensitivities stay continuous), but it jumps where the transformation
// saturates (|eps_tr| = eps_m: the flow stops). There the sensitivities jump by
//   s+ = s- + (f- - f+) d tau / dp,   d tau / dp = -(g_y s- + g_p) / (g_y f-),
// with g = |eps_tr| - eps_m (g_p = -1 for eps_m): the root is located by CVODES' rootfinding,
// the jump applied and the integration restarted at the root.
#include <cvodes/cvodes.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <array>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <memory>
#include <string>
#include <utility>

#include "smawave/calibrate/calibrate.hpp"
#include "smawave/core/error.hpp"
#include "smawave/sundials/callback.hpp"
#include "smawave/sundials/check.hpp"
#include "smawave/sundials/owners.hpp"

namespace smawave::calibrate {

namespace {

struct MaterialKey {
  const char* key;
  double MaterialParams::*field;
  double to_si;  // SI per key unit
};
// The numeric material keys the point ODE reads (the path's own strain rate,
// material.nominal_strain_rate_per_s, is left out: it moves the path too).
constexpr double MPa = 1e6;
const MaterialKey kMaterial[] = {
    {"material.E_A_MPa", &MaterialParams::E_A, MPa},
    {"material.E_M_MPa", &MaterialParams::E_M, MPa},
    {"material.sigma_s0_tr_MPa", &MaterialParams::sigma_s0_tr, MPa},
    {"material.sigma_f0_tr_MPa", &MaterialParams::sigma_f0_tr, MPa},
    {"material.sigma_y0_p_MPa", &MaterialParams::sigma_y0_p, MPa},
    {"material.eps_m", &MaterialParams::eps_m, 1.0},
    {"material.C_A_MPa_per_K", &MaterialParams::C_A, MPa},
    {"material.C_M_MPa_per_K", &MaterialParams::C_M, MPa},
    {"material.C1", &MaterialParams::C1, 1.0},
    {"material.C2", &MaterialParams::C2, 1.0},
    {"material.C3", &MaterialParams::C3, 1.0},
    {"material.k1_MPa", &MaterialParams::k1, MPa},
    {"material.k2", &MaterialParams::k2, 1.0},
    {"material.k3_MPa", &MaterialParams::k3, MPa},
    {"material.k4", &MaterialParams::k4, 1.0},
    {"material.Z1_MPa", &MaterialParams::Z1, MPa},
    {"material.Z2_MPa", &MaterialParams::Z2, MPa},
    {"material.n1", &MaterialParams::n1, 1.0},
    {"material.n2", &MaterialParams::n2, 1.0},
    {"material.m", &MaterialParams::m, 1.0},
    {"material.R1_MPa", &MaterialParams::R1, MPa},
    {"material.rate_ref_per_s", &MaterialParams::rate_ref, 1.0},
    {"material.ref_strain_rate_per_s", &MaterialParams::ref_strain_rate, 1.0},
    {"material.temperature_K", &MaterialParams::temperature, 1.0},
    {"material.T0_K", &MaterialParams::T0, 1.0},
};

const MaterialKey* material_key(const std::string& key) {
  for (const auto& k : kMaterial)
    if (key == k.key) return &k;
  return nullptr;
}

bool unseen(const std::string& key) {
  for (const char* t : {"rod.", "loading.", "output.", "limits."})
    if (key.rfind(t, 0) == 0) return true;
  return false;
}

// Owners of the SUNDIALS objects: the SUNDIALS layer's (smawave/sundials/owners.hpp); the CVODES
// memory is named here, where cvodes.h (not the layer's cvode.h) declares CVodeFree.
using sundials::Context;
using sundials::LinSol;
using sundials::Matrix;
using sundials::NVector;
using CvMem = sundials::Memory<CVodeFree>;

// The sensitivity vectors (an N_Vector array).
class VectorArray {
 public:
  VectorArray(int n, N_Vector like) : n_(n), v_(n > 0 ? N_VCloneVectorArray(n, like) : nullptr) {
    if (n > 0 && !v_) throw SolverError("cvodes", "N_VCloneVectorArray", -1, "SUN_ERR_MEM", 0.0);
  }
  VectorArray(const VectorArray&) = delete;
  VectorArray& operator=(const VectorArray&) = delete;
  ~VectorArray() {
    if (v_) N_VDestroyVectorArray(v_, n_);
  }
  N_Vector* get() const noexcept { return v_; }
  double* operator[](int i) const { return N_VGetArrayPointer(v_[i]); }

 private:
  int n_;
  N_Vector* v_;
};

struct UserData {
  MaterialParams base;
  Physics phys;
  double eps_dot = 0.0;
  std::vector<double> p;  // SI values; CVODES perturbs them in its difference quotients
  std::vector<const MaterialKey*> map;
  sundials::CallbackGuard guard;  // no exception crosses into CVODES
  // Each mode's right-hand side is smooth: before saturation the flow's rates at |eps_tr| >=
  // eps_m are those just below it (a continuous extension, so that CVODES' Newton iterations and
  // difference quotients never see the switch); after the root the transformation flow is off.
  bool saturated = false;
  std::array<bool, 3> done{};  // events passed (their root functions are held at +1)
  void rates(const State1D& y, State1D& d) const {
    const MaterialParams mp = params();
    Physics ph = phys;
    State1D z = y;
    if (saturated) ph.transformation = false;
    else if (std::abs(z.eps_tr) >= mp.eps_m) z.eps_tr = (z.eps_tr < 0.0 ? -1.0 : 1.0) * mp.eps_m * (1.0 - 1e-12);
    Model1D(mp, ph).rates(z, eps_dot, d);
  }
  MaterialParams params() const {
    MaterialParams m = base;
    for (std::size_t j = 0; j < map.size(); ++j) m.*(map[j]->field) = p[j];
    return m;
  }
};

// No exception crosses into C: stored and rethrown after CVODE returns.
int rhs(double /*t*/, N_Vector y, N_Vector ydot, void* ud) {
  auto* u = static_cast<UserData*>(ud);
  return u->guard([&] {
    State1D d;
    u->rates(State1D::unpack(N_VGetArrayPointer(y)), d);
    d.store(N_VGetArrayPointer(ydot));
    for (int i = 0; i < 6; ++i)
      if (!std::isfinite(N_VGetArrayPointer(ydot)[i])) return 1;  // recoverable: a smaller step
    return 0;
  });
}

int jac(double /*t*/, N_Vector y, N_Vector /*fy*/, SUNMatrix J, void* ud, N_Vector, N_Vector, N_Vector) {
  auto* u = static_cast<UserData*>(ud);
  return u->guard([&] {
    Physics ph = u->phys;
    if (u->saturated) ph.transformation = false;
    const Model1D m(u->params(), ph);
    Jacobian6 a;
    m.jacobian(State1D::unpack(N_VGetArrayPointer(y)), u->eps_dot, a);
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 6; ++j) SM_ELEMENT_D(J, i, j) = a[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)];
    return 0;
  });
}

// The stage boundaries of monotone loading: transformation onset (F_tr = 0), saturation
// (|eps_tr| = eps_m), plastic onset (F_p = 0), as functions of the state and the parameters.
constexpr int kEvents = 3;
const char* const kEventName[kEvents] = {"transformation_onset", "saturation", "plastic_onset"};
double event_g(int k, const State1D& y, const MaterialParams& mp, const Physics& ph, double eps_dot) {
  if (k == 1) return std::abs(y.eps_tr) - mp.eps_m;
  const Model1D m(mp, ph);
  const Thresholds th = m.thresholds_for(eps_dot);
  return k == 0 ? m.F_tr(y, th) : m.F_p(y, th);
}

int roots(double /*t*/, N_Vector y, double* g, void* ud) {
  auto* u = static_cast<UserData*>(ud);
  return u->guard([&] {
    const State1D s = State1D::unpack(N_VGetArrayPointer(y));
    const MaterialParams mp = u->params();
    for (int k = 0; k < kEvents; ++k) g[k] = u->done[static_cast<std::size_t>(k)] ? 1.0 : event_g(k, s, mp, u->phys, u->eps_dot);
    return 0;
  });
}

}  // namespace

bool cvodes_supports(const std::string& key) { return material_key(key) || unseen(key); }

std::vector<std::string> cvodes_keys() {
  std::vector<std::string> out;
  for (const auto& k : kMaterial) out.emplace_back(k.key);
  return out;
}

namespace {

// One path's CVODES integration with its sensitivities (see point_sensitivity). The members are
// created in the order the integration needs them and destroyed in the reverse order.
class SensitivityRun {
 public:
  SensitivityRun(const Scene& s, const std::vector<std::string>& keys, double rate, double eps_max, int samples)
      : s_(s), keys_(keys), eps_max_(eps_max), samples_(samples) {
    if (!(eps_max != 0.0) || !(rate != 0.0) || samples < 2)
      throw InputError(s.source, "point", "", "a sensitivity path needs a nonzero strain, a nonzero rate and 2 samples");
    u_.base = s.material;
    u_.phys = s.physics;
    u_.eps_dot = std::abs(rate) * (eps_max < 0.0 ? -1.0 : 1.0);
    for (const auto& k : keys) {
      const MaterialKey* mk = material_key(k);
      if (!mk && !unseen(k))
        throw InputError("--params", k, "", "CVODES sensitivities cover the material keys the point ODE reads and the rod, "
                                            "loading and output keys it does not; not this one");
      out_.seen.push_back(mk != nullptr);
      column_.push_back(mk ? static_cast<int>(u_.map.size()) : -1);
      if (mk) {
        u_.map.push_back(mk);
        u_.p.push_back(s.material.*(mk->field));
      }
    }
    ns_ = static_cast<int>(u_.map.size());
    pbar_.resize(u_.p.size());
    // pbar sets the difference quotients' parameter step, pbar sqrt(rtol): 1e-3 |p| keeps it well
    // inside the strain window before saturation where n = |eps_tr| / eps_m has its kink (with |p|
    // the eps_m quotient straddled the kink over the last 4e-5 of strain and was 12% off there).
    for (std::size_t j = 0; j < u_.p.size(); ++j)
      pbar_[j] = 1e-3 * (u_.p[j] != 0.0 ? std::abs(u_.p[j]) : u_.map[j]->to_si);
    t_end_ = std::abs(eps_max / u_.eps_dot);
  }

  PointSensitivity run() {
    setup();
    void* m = cv_.get();
    out_.dsigma.assign(keys_.size(), std::vector<double>(static_cast<std::size_t>(samples_), 0.0));
    for (int i = 0; i < samples_; ++i) {
      const double e = eps_max_ * i / (samples_ - 1);
      const double tout = e / u_.eps_dot;
      while (i > 0 && t_ < tout) {
        const int flag = CVode(m, tout, y_.get(), &t_, CV_NORMAL);
        check(flag, "CVode");
        if (flag != CV_ROOT_RETURN) break;
        int found[kEvents] = {0, 0, 0};
        check(CVodeGetRootInfo(m, found), "CVodeGetRootInfo");
        reintegrate_to_root();
        on_roots(found);
        keep_output();
      }
      if (ns_ > 0 && i > 0) check(CVodeGetSens(m, &t_, yS_->get()), "CVodeGetSens");
      keep_output();
      out_.eps.push_back(e);
      out_.sigma.push_back(N_VGetArrayPointer(y_.get())[0]);
      for (std::size_t k = 0; k < keys_.size(); ++k)
        if (column_[k] >= 0)
          out_.dsigma[k][static_cast<std::size_t>(i)] =
              (*yS_)[column_[k]][0] * u_.map[static_cast<std::size_t>(column_[k])]->to_si;
    }
    long nst = 0, nfe = 0;
    CVodeGetNumSteps(m, &nst);
    CVodeGetNumRhsEvals(m, &nfe);
    out_.steps = nst;
    out_.rhs_evals = nfe;
    return std::move(out_);
  }

 private:
  void check(int flag, const char* fn) {
    u_.guard.rethrow_if_any();
    sundials::check(flag, sundials::Family::cvode, "cvodes", fn, t_);
  }

  // CVODES (BDF, dense direct solver, rootfinding on the stage boundaries, staggered
  // sensitivities) and the copy of the last output.
  void setup() {
    ctx_ = sundials::make_context();
    y_ = NVector(N_VNew_Serial(6, ctx_.get()));
    atol_ = NVector(N_VNew_Serial(6, ctx_.get()));
    if (!y_.get() || !atol_.get()) throw SolverError("cvodes", "N_VNew_Serial", -1, "SUN_ERR_MEM", 0.0);
    N_VConst(0.0, y_.get());
    for (int i = 0; i < 6; ++i) N_VGetArrayPointer(atol_.get())[i] = s_.solver.point.atol[static_cast<std::size_t>(i)];
    yS_ = std::make_unique<VectorArray>(ns_, y_.get());
    for (int j = 0; j < ns_; ++j) N_VConst(0.0, yS_->get()[j]);
    A_ = Matrix(SUNDenseMatrix(6, 6, ctx_.get()));
    LS_ = LinSol(SUNLinSol_Dense(y_.get(), A_.get(), ctx_.get()));
    cv_ = CvMem(CVodeCreate(CV_BDF, ctx_.get()));
    if (!A_.get() || !LS_.get() || !cv_.get()) throw SolverError("cvodes", "CVodeCreate", -1, "CV_MEM_NULL", 0.0);
    void* m = cv_.get();
    check(CVodeInit(m, rhs, 0.0, y_.get()), "CVodeInit");
    check(CVodeSetUserData(m, &u_), "CVodeSetUserData");
    check(CVodeSVtolerances(m, s_.solver.point.rtol, atol_.get()), "CVodeSVtolerances");
    check(CVodeSetLinearSolver(m, LS_.get(), A_.get()), "CVodeSetLinearSolver");
    check(CVodeSetJacFn(m, jac), "CVodeSetJacFn");
    check(CVodeSetMaxNumSteps(m, 200000), "CVodeSetMaxNumSteps");
    check(CVodeSetErrFile(m, nullptr), "CVodeSetErrFile");  // the SolverError reports instead
    u_.done = {!s_.physics.transformation, !s_.physics.transformation, !s_.physics.plasticity};
    check(CVodeRootInit(m, kEvents, roots), "CVodeRootInit");
    check(CVodeSetRootDirection(m, dirs_), "CVodeSetRootDirection");
    // Output every sample: no step longer than a sample interval (the onsets are located by roots).
    check(CVodeSetMaxStep(m, std::abs(eps_max_ / u_.eps_dot) / (samples_ - 1)), "CVodeSetMaxStep");
    if (ns_ > 0) {
      check(CVodeSensInit1(m, ns_, CV_STAGGERED, nullptr, yS_->get()), "CVodeSensInit1");
      check(CVodeSetSensParams(m, u_.p.data(), pbar_.data(), nullptr), "CVodeSetSensParams");
      check(CVodeSetSensDQMethod(m, CV_CENTERED, 0.0), "CVodeSetSensDQMethod");
      check(CVodeSensEEtolerances(m), "CVodeSensEEtolerances");
      check(CVodeSetSensErrCon(m, SUNTRUE), "CVodeSetSensErrCon");
    }
    // The last output (state and sensitivities), where an event's re-integration starts.
    y_prev_ = NVector(N_VClone(y_.get()));
    if (!y_prev_.get()) throw SolverError("cvodes", "N_VClone", -1, "SUN_ERR_MEM", 0.0);
    yS_prev_ = std::make_unique<VectorArray>(ns_, y_.get());
    N_VScale(1.0, y_.get(), y_prev_.get());
    for (int j = 0; j < ns_; ++j) N_VConst(0.0, yS_prev_->get()[j]);
  }

  // The step that found the root crossed it, and past the root the right-hand side has a kink:
  // its interpolant is not accurate at the root. Integrate again from the last output with the
  // root as stop time, so that no step crosses it.
  void reintegrate_to_root() {
    void* m = cv_.get();
    const double t_root = t_;
    N_VScale(1.0, y_prev_.get(), y_.get());
    for (int j = 0; j < ns_; ++j) N_VScale(1.0, yS_prev_->get()[j], yS_->get()[j]);
    t_ = t_prev_;
    check(CVodeReInit(m, t_, y_.get()), "CVodeReInit");
    if (ns_ > 0) check(CVodeSensReInit(m, CV_STAGGERED, yS_->get()), "CVodeSensReInit");
    check(CVodeRootInit(m, 0, nullptr), "CVodeRootInit");
    check(CVodeSetStopTime(m, t_root), "CVodeSetStopTime");
    while (t_ < t_root) check(CVode(m, t_root, y_.get(), &t_, CV_NORMAL), "CVode");
    check(CVodeSetStopTime(m, 2.0 * t_end_), "CVodeSetStopTime");
    check(CVodeRootInit(m, kEvents, roots), "CVodeRootInit");
    check(CVodeSetRootDirection(m, dirs_), "CVodeSetRootDirection");
  }

  // At the root: each event found (its position and its derivatives), the saturation's jump of
  // the sensitivities, and the restart.
  void on_roots(const int* found) {
    void* m = cv_.get();
    double* yv = N_VGetArrayPointer(y_.get());
    if (ns_ > 0) check(CVodeGetSens(m, &t_, yS_->get()), "CVodeGetSens");
    const State1D here = State1D::unpack(yv);
    State1D fm;
    u_.rates(here, fm);  // the rates before the event (before saturation: the flowing ones)
    for (int k = 0; k < kEvents; ++k) {
      if (!found[k] || u_.done[static_cast<std::size_t>(k)]) continue;
      u_.done[static_cast<std::size_t>(k)] = true;
      std::vector<double> dtau;
      out_.events.push_back(event_at(k, here, fm, dtau));
      if (k == 1) saturate(here, fm, dtau, yv);
    }
    if (!(found[1] && u_.saturated)) {
      check(CVodeReInit(m, t_, y_.get()), "CVodeReInit");  // restart at the root: the stop time ended the step
      if (ns_ > 0) check(CVodeSensReInit(m, CV_STAGGERED, yS_->get()), "CVodeSensReInit");
    }
  }

  // Event k at the current root. d tau / dp = -(dg/dp at fixed t) / (dg/dt), both by centred
  // differences of g along (s, e_p) and along f; the boundary's strain and stress move by
  // eps_dot d tau/dp and s_sigma + f_sigma d tau/dp. dtau receives d tau / dp per parameter.
  PointSensitivity::Event event_at(int k, const State1D& here, const State1D& fm, std::vector<double>& dtau) {
    const MaterialParams mp = u_.params();
    const double dt = 1e-7 * std::abs(eps_max_ / u_.eps_dot);
    auto along = [&](const State1D& dir_y, double step, const MaterialParams& a, const MaterialParams& b) {
      State1D yp = here, ym = here;
      const auto d = dir_y.pack();
      auto hp = yp.pack(), hm = ym.pack();
      for (int c = 0; c < 6; ++c) {
        hp[static_cast<std::size_t>(c)] += step * d[static_cast<std::size_t>(c)];
        hm[static_cast<std::size_t>(c)] -= step * d[static_cast<std::size_t>(c)];
      }
      return (event_g(k, State1D::unpack(hp.data()), a, u_.phys, u_.eps_dot) -
              event_g(k, State1D::unpack(hm.data()), b, u_.phys, u_.eps_dot)) / (2.0 * step);
    };
    const double gdot = along(fm, dt, mp, mp);
    PointSensitivity::Event ev;
    ev.kind = kEventName[k];
    ev.eps = u_.eps_dot * t_;
    ev.sigma = here.stress;
    ev.deps.assign(keys_.size(), 0.0);
    ev.dsigma.assign(keys_.size(), 0.0);
    dtau.assign(static_cast<std::size_t>(ns_), 0.0);
    for (int j = 0; j < ns_ && gdot > 0.0; ++j) {
      const double dp = 1e-6 * pbar_[static_cast<std::size_t>(j)];
      MaterialParams a = mp, b = mp;
      a.*(u_.map[static_cast<std::size_t>(j)]->field) += dp;
      b.*(u_.map[static_cast<std::size_t>(j)]->field) -= dp;
      const double gp = along(State1D::unpack((*yS_)[j]), dp, a, b);
      dtau[static_cast<std::size_t>(j)] = -gp / gdot;
    }
    for (std::size_t q = 0; q < keys_.size(); ++q)
      if (column_[q] >= 0) {
        const auto j = static_cast<std::size_t>(column_[q]);
        ev.deps[q] = u_.eps_dot * dtau[j] * u_.map[j]->to_si;
        ev.dsigma[q] = ((*yS_)[column_[q]][0] + fm.stress * dtau[j]) * u_.map[j]->to_si;
      }
    return ev;
  }

  // Saturation: the right-hand side jumps (the flow stops), so do the sensitivities:
  // s+ = s- + (f- - f+) d tau/dp; eps_tr snapped onto +-eps_m; restart.
  void saturate(const State1D& here, const State1D& fm, const std::vector<double>& dtau, double* yv) {
    void* m = cv_.get();
    const MaterialParams mp = u_.params();
    const double sgn = yv[1] < 0.0 ? -1.0 : 1.0;
    State1D after = here, fp;
    after.eps_tr = sgn * mp.eps_m;
    u_.saturated = true;
    u_.rates(after, fp);
    const auto a = fm.pack(), b = fp.pack();
    for (int j = 0; j < ns_; ++j)
      for (int c = 0; c < 6; ++c)
        (*yS_)[j][c] += (a[static_cast<std::size_t>(c)] - b[static_cast<std::size_t>(c)]) * dtau[static_cast<std::size_t>(j)];
    yv[1] = after.eps_tr;
    check(CVodeReInit(m, t_, y_.get()), "CVodeReInit");
    if (ns_ > 0) check(CVodeSensReInit(m, CV_STAGGERED, yS_->get()), "CVodeSensReInit");
  }

  // The current state and sensitivities become the last output.
  void keep_output() {
    N_VScale(1.0, y_.get(), y_prev_.get());
    for (int j = 0; j < ns_; ++j) N_VScale(1.0, yS_->get()[j], yS_prev_->get()[j]);
    t_prev_ = t_;
  }

  const Scene& s_;
  const std::vector<std::string>& keys_;
  const double eps_max_;
  const int samples_;
  UserData u_;
  PointSensitivity out_;
  std::vector<int> column_;  // key index -> sensitivity index (-1: not seen)
  int ns_ = 0;
  std::vector<double> pbar_;
  double t_end_ = 0.0, t_ = 0.0, t_prev_ = 0.0;
  int dirs_[kEvents] = {1, 1, 1};  // NOLINT: CVODES keeps a copy
  Context ctx_;
  NVector y_, atol_;
  std::unique_ptr<VectorArray> yS_;
  Matrix A_;
  LinSol LS_;
  CvMem cv_;
  NVector y_prev_;
  std::unique_ptr<VectorArray> yS_prev_;
};

}  // namespace

PointSensitivity point_sensitivity(const Scene& s, const std::vector<std::string>& keys, double rate,
                                   double eps_max, int samples) {
  return SensitivityRun(s, keys, rate, eps_max, samples).run();
}

}  // namespace smawave::calibrate
