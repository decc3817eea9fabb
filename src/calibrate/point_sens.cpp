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

PointSensitivity point_sensitivity(const Scene& s, const std::vector<std::string>& keys, double rate,
                                   double eps_max, int samples) {
  if (!(eps_max != 0.0) || !(rate != 0.0) || samples < 2)
    throw InputError(s.source, "point", "", "a sensitivity path needs a nonzero strain, a nonzero rate and 2 samples");
  UserData u;
  u.base = s.material;
  u.phys = s.physics;
  u.eps_dot = std::abs(rate) * (eps_max < 0.0 ? -1.0 : 1.0);
  PointSensitivity out;
  std::vector<int> column;  // key index -> sensitivity index (-1: not seen)
  for (const auto& k : keys) {
    const MaterialKey* mk = material_key(k);
    if (!mk && !unseen(k))
      throw InputError("--params", k, "", "CVODES sensitivities cover the material keys the point ODE reads and the rod, "
                                          "loading and output keys it does not; not this one");
    out.seen.push_back(mk != nullptr);
    column.push_back(mk ? static_cast<int>(u.map.size()) : -1);
    if (mk) {
      u.map.push_back(mk);
      u.p.push_back(s.material.*(mk->field));
    }
  }
  const int ns = static_cast<int>(u.map.size());
  std::vector<double> pbar(u.p.size());
  // pbar sets the difference quotients' parameter step, pbar sqrt(rtol): 1e-3 |p| keeps it well
  // inside the strain window before saturation where n = |eps_tr| / eps_m has its kink (with |p|
  // the eps_m quotient straddled the kink over the last 4e-5 of strain and was 12% off there).
  for (std::size_t j = 0; j < u.p.size(); ++j) pbar[j] = 1e-3 * (u.p[j] != 0.0 ? std::abs(u.p[j]) : u.map[j]->to_si);

  Context ctx = sundials::make_context();
  NVector y(N_VNew_Serial(6, ctx.get())), atol(N_VNew_Serial(6, ctx.get()));
  if (!y.get() || !atol.get()) throw SolverError("cvodes", "N_VNew_Serial", -1, "SUN_ERR_MEM", 0.0);
  N_VConst(0.0, y.get());
  for (int i = 0; i < 6; ++i) N_VGetArrayPointer(atol.get())[i] = s.solver.point.atol[static_cast<std::size_t>(i)];
  VectorArray yS(ns, y.get());
  for (int j = 0; j < ns; ++j) N_VConst(0.0, yS.get()[j]);
  Matrix A(SUNDenseMatrix(6, 6, ctx.get()));
  LinSol LS(SUNLinSol_Dense(y.get(), A.get(), ctx.get()));
  CvMem cv(CVodeCreate(CV_BDF, ctx.get()));
  if (!A.get() || !LS.get() || !cv.get()) throw SolverError("cvodes", "CVodeCreate", -1, "CV_MEM_NULL", 0.0);
  void* m = cv.get();
  double t = 0.0;
  auto check = [&](int flag, const char* fn) {
    u.guard.rethrow_if_any();
    sundials::check(flag, sundials::Family::cvode, "cvodes", fn, t);
  };
  check(CVodeInit(m, rhs, 0.0, y.get()), "CVodeInit");
  check(CVodeSetUserData(m, &u), "CVodeSetUserData");
  check(CVodeSVtolerances(m, s.solver.point.rtol, atol.get()), "CVodeSVtolerances");
  check(CVodeSetLinearSolver(m, LS.get(), A.get()), "CVodeSetLinearSolver");
  check(CVodeSetJacFn(m, jac), "CVodeSetJacFn");
  check(CVodeSetMaxNumSteps(m, 200000), "CVodeSetMaxNumSteps");
  check(CVodeSetErrFile(m, nullptr), "CVodeSetErrFile");  // the SolverError reports instead
  u.done = {!s.physics.transformation, !s.physics.transformation, !s.physics.plasticity};
  check(CVodeRootInit(m, kEvents, roots), "CVodeRootInit");
  int dirs[kEvents] = {1, 1, 1};  // NOLINT: CVODES keeps a copy
  check(CVodeSetRootDirection(m, dirs), "CVodeSetRootDirection");
  // Output every sample: no step longer than a sample interval (the onsets are located by roots).
  check(CVodeSetMaxStep(m, std::abs(eps_max / u.eps_dot) / (samples - 1)), "CVodeSetMaxStep");
  if (ns > 0) {
    check(CVodeSensInit1(m, ns, CV_STAGGERED, nullptr, yS.get()), "CVodeSensInit1");
    check(CVodeSetSensParams(m, u.p.data(), pbar.data(), nullptr), "CVodeSetSensParams");
    check(CVodeSetSensDQMethod(m, CV_CENTERED, 0.0), "CVodeSetSensDQMethod");
    check(CVodeSensEEtolerances(m), "CVodeSensEEtolerances");
    check(CVodeSetSensErrCon(m, SUNTRUE), "CVodeSetSensErrCon");
  }

  // The last output (state and sensitivities), where an event's re-integration starts.
  NVector y_prev(N_VClone(y.get()));
  if (!y_prev.get()) throw SolverError("cvodes", "N_VClone", -1, "SUN_ERR_MEM", 0.0);
  VectorArray yS_prev(ns, y.get());
  N_VScale(1.0, y.get(), y_prev.get());
  for (int j = 0; j < ns; ++j) N_VConst(0.0, yS_prev.get()[j]);
  double t_prev = 0.0;
  const double t_end = std::abs(eps_max / u.eps_dot);
  out.dsigma.assign(keys.size(), std::vector<double>(static_cast<std::size_t>(samples), 0.0));
  for (int i = 0; i < samples; ++i) {
    const double e = eps_max * i / (samples - 1);
    const double tout = e / u.eps_dot;
    while (i > 0 && t < tout) {
      const int flag = CVode(m, tout, y.get(), &t, CV_NORMAL);
      check(flag, "CVode");
      if (flag != CV_ROOT_RETURN) break;
      int found[kEvents] = {0, 0, 0};
      check(CVodeGetRootInfo(m, found), "CVodeGetRootInfo");
      // The step that found the root crossed it, and past the root the right-hand side has a
      // kink: its interpolant is not accurate at the root. Integrate again from the last output
      // with the root as stop time, so that no step crosses it.
      {
        const double t_root = t;
        N_VScale(1.0, y_prev.get(), y.get());
        for (int j = 0; j < ns; ++j) N_VScale(1.0, yS_prev.get()[j], yS.get()[j]);
        t = t_prev;
        check(CVodeReInit(m, t, y.get()), "CVodeReInit");
        if (ns > 0) check(CVodeSensReInit(m, CV_STAGGERED, yS.get()), "CVodeSensReInit");
        check(CVodeRootInit(m, 0, nullptr), "CVodeRootInit");
        check(CVodeSetStopTime(m, t_root), "CVodeSetStopTime");
        while (t < t_root) check(CVode(m, t_root, y.get(), &t, CV_NORMAL), "CVode");
        check(CVodeSetStopTime(m, 2.0 * t_end), "CVodeSetStopTime");
        check(CVodeRootInit(m, kEvents, roots), "CVodeRootInit");
        check(CVodeSetRootDirection(m, dirs), "CVodeSetRootDirection");
      }
      double* yv = N_VGetArrayPointer(y.get());
      if (ns > 0) check(CVodeGetSens(m, &t, yS.get()), "CVodeGetSens");
      const State1D here = State1D::unpack(yv);
      State1D fm;
      u.rates(here, fm);  // the rates before the event (before saturation: the flowing ones)
      for (int k = 0; k < kEvents; ++k) {
        if (!found[k] || u.done[static_cast<std::size_t>(k)]) continue;
        u.done[static_cast<std::size_t>(k)] = true;
        // d tau / dp = -(dg/dp at fixed t) / (dg/dt), both by centred differences of g along
        // (s, e_p) and along f; the boundary's strain and stress move by eps_dot d tau/dp and
        // s_sigma + f_sigma d tau/dp.
        const MaterialParams mp = u.params();
        const double dt = 1e-7 * std::abs(eps_max / u.eps_dot);
        auto along = [&](const State1D& dir_y, double step, const MaterialParams& a, const MaterialParams& b) {
          State1D yp = here, ym = here;
          const auto d = dir_y.pack();
          auto hp = yp.pack(), hm = ym.pack();
          for (int c = 0; c < 6; ++c) {
            hp[static_cast<std::size_t>(c)] += step * d[static_cast<std::size_t>(c)];
            hm[static_cast<std::size_t>(c)] -= step * d[static_cast<std::size_t>(c)];
          }
          return (event_g(k, State1D::unpack(hp.data()), a, u.phys, u.eps_dot) -
                  event_g(k, State1D::unpack(hm.data()), b, u.phys, u.eps_dot)) / (2.0 * step);
        };
        const double gdot = along(fm, dt, mp, mp);
        PointSensitivity::Event ev;
        ev.kind = kEventName[k];
        ev.eps = u.eps_dot * t;
        ev.sigma = here.stress;
        ev.deps.assign(keys.size(), 0.0);
        ev.dsigma.assign(keys.size(), 0.0);
        std::vector<double> dtau(static_cast<std::size_t>(ns), 0.0);
        for (int j = 0; j < ns && gdot > 0.0; ++j) {
          const double dp = 1e-6 * pbar[static_cast<std::size_t>(j)];
          MaterialParams a = mp, b = mp;
          a.*(u.map[static_cast<std::size_t>(j)]->field) += dp;
          b.*(u.map[static_cast<std::size_t>(j)]->field) -= dp;
          const double gp = along(State1D::unpack(yS[j]), dp, a, b);
          dtau[static_cast<std::size_t>(j)] = -gp / gdot;
        }
        for (std::size_t q = 0; q < keys.size(); ++q)
          if (column[q] >= 0) {
            const auto j = static_cast<std::size_t>(column[q]);
            ev.deps[q] = u.eps_dot * dtau[j] * u.map[j]->to_si;
            ev.dsigma[q] = (yS[column[q]][0] + fm.stress * dtau[j]) * u.map[j]->to_si;
          }
        out.events.push_back(ev);
        if (k == 1) {
          // Saturation: the right-hand side jumps (the flow stops), so do the sensitivities:
          // s+ = s- + (f- - f+) d tau/dp; eps_tr snapped onto +-eps_m; restart.
          const double sgn = yv[1] < 0.0 ? -1.0 : 1.0;
          State1D after = here, fp;
          after.eps_tr = sgn * mp.eps_m;
          u.saturated = true;
          u.rates(after, fp);
          const auto a = fm.pack(), b = fp.pack();
          for (int j = 0; j < ns; ++j)
            for (int c = 0; c < 6; ++c)
              yS[j][c] += (a[static_cast<std::size_t>(c)] - b[static_cast<std::size_t>(c)]) * dtau[static_cast<std::size_t>(j)];
          yv[1] = after.eps_tr;
          check(CVodeReInit(m, t, y.get()), "CVodeReInit");
          if (ns > 0) check(CVodeSensReInit(m, CV_STAGGERED, yS.get()), "CVodeSensReInit");
        }
      }
      if (!(found[1] && u.saturated)) {
        check(CVodeReInit(m, t, y.get()), "CVodeReInit");  // restart at the root: the stop time ended the step
        if (ns > 0) check(CVodeSensReInit(m, CV_STAGGERED, yS.get()), "CVodeSensReInit");
      }
      N_VScale(1.0, y.get(), y_prev.get());
      for (int j = 0; j < ns; ++j) N_VScale(1.0, yS.get()[j], yS_prev.get()[j]);
      t_prev = t;
    }
    if (ns > 0 && i > 0) check(CVodeGetSens(m, &t, yS.get()), "CVodeGetSens");
    N_VScale(1.0, y.get(), y_prev.get());
    for (int j = 0; j < ns; ++j) N_VScale(1.0, yS.get()[j], yS_prev.get()[j]);
    t_prev = t;
    out.eps.push_back(e);
    out.sigma.push_back(N_VGetArrayPointer(y.get())[0]);
    for (std::size_t k = 0; k < keys.size(); ++k)
      if (column[k] >= 0) out.dsigma[k][static_cast<std::size_t>(i)] = yS[column[k]][0] * u.map[static_cast<std::size_t>(column[k])]->to_si;
  }
  long nst = 0, nfe = 0;
  CVodeGetNumSteps(m, &nst);
  CVodeGetNumRhsEvals(m, &nfe);
  out.steps = nst;
  out.rhs_evals = nfe;
  return out;
}

}  // namespace smawave::calibrate
