// Backward-Euler point integrators: return-map (Newton, consistent tangent) and semi-implicit
// (the paper's iteration, section 2.5, Steps 1-8 with the convergence test of eq. 46).
//
// Both solve the same backward-Euler equations over a step h with the strain increment
// de = eps_dot h. The unknowns are the inelastic multipliers g1 = lambda_1 h, g2 = lambda_2 h
// (the equivalent inelastic strain increments of eqs. 36b, 37b); with the flow directions
// d_i = sign of the elastic trial relative to the back stress, every state variable at the end
// of the step follows in closed form from (g1, g2):
//   eps_tr = eps_tr_n + d1 g1,   n = |eps_tr| / eps_m,   E = E(n)                (38a, 40a)
//   a = (a_n + 3/2 k1 d1 g1) / (1 + k2 g1),  b = (b_n + 3/2 k3 d2 g2) / (1 + k4 g2)  (36c, 37c)
//   R = (R_n + m R1 g2) / (1 + m g2)                                              (39)
//   sigma = sigma_n + E (de - d1 g1 - d2 g2)                                      (40b, 41c)
// and the equations are g_i = h rate_ref <F_i / Z_i>^n_i (eqs. 44a, 45a).
//  - return-map: Newton's method on them (once the flow is stiff, on the inverted form
//    F_i = Z_i u_i in u_i = (g_i / (rate_ref h))^(1/n_i)), then the consistent tangent.
//  - semi-implicit: the paper's fixed-point iteration g^(k+1) = h rate_ref <F(g^(k))/Z>^n, started
//    from delta_0 = h lambda(y_n) (Step 1: the flow rates at the start of the step; 0 at an onset)
//    and stopped by eq. (46) |g^(k+1) - g^(k)| < err g^(k). Both methods start from this guess.
//    The fixed point contracts only when h dlambda/dF E < 1 (about h < 70 ns in the transforming
//    tension state at 1000 1/s). When it does not converge within max_iters, or diverges, the
//    step is split into two halves (recursively, at most 30 levels) and stats.not_converged is
//    incremented once per failed attempt. Safeguards (rejections that split the step, never
//    changes of an accepted solution): an iterate k > 0 with an active flow past its threshold
//    (F_i <= 0) has overshot and would only cycle through 0; an iterate past the remaining
//    capacity is saturation only when h lambda_1(F_1) at the capacity still exceeds it;
//    growing successive differences (k >= 2) end the iteration at once.
// Saturation: if the transformation increment would carry |eps_tr| past eps_m, it is capped at
// the remaining capacity g1 = eps_m - d1 eps_tr_n and the transformation equation is dropped
// (n = 1 at the end of the step, where the flow is blocked). Active sets are checked after the
// solve: a flow that was off in the trial but is on at the solution is switched on and the step
// re-solved (at most 4 passes).
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "common.hpp"

namespace smawave::detail {

namespace {

constexpr double sgn(double x) noexcept { return x < 0.0 ? -1.0 : 1.0; }

struct Eval {
  State1D y;
  double E = 0.0;
  double F1 = 0.0, F2 = 0.0;
  double F1_g1 = 0.0, F1_g2 = 0.0, F2_g1 = 0.0, F2_g2 = 0.0;  // dF_i / dg_j
  double s_g1 = 0.0, s_g2 = 0.0;                              // d sigma / dg_j
  double nn = 0.0, dn = 0.0, a_g1 = 0.0, b_g2 = 0.0, R_g2 = 0.0;  // parts of the above
};

struct Step {
  const Model1D& m;
  State1D yn;
  double de = 0.0, h = 0.0;
  Thresholds th;
  double d1 = 1.0, d2 = 1.0;

  // eval() in three parts, so that a solve with one flow active computes the other flow's part
  // once (part_tr depends on g1 only, part_p on g2 only); eval() is the three in a row, with the
  // same operations in the same order.
  void part_tr(double g1, Eval& o) const noexcept {
    const MaterialParams& p = m.params();
    const double H1 = 1.5 * p.k1;
    State1D& y = o.y;
    y.eps_tr = yn.eps_tr + d1 * g1;
    const double ae = std::abs(y.eps_tr);
    o.nn = std::min(ae / p.eps_m, 1.0);
    o.dn = (ae > 0.0 && ae < p.eps_m) ? d1 * sgn(y.eps_tr) / p.eps_m : 0.0;
    o.E = (1.0 - o.nn) * p.E_A + o.nn * p.E_M;
    y.a = (yn.a + H1 * d1 * g1) / (1.0 + p.k2 * g1);
    o.a_g1 = (H1 * d1 - p.k2 * y.a) / (1.0 + p.k2 * g1);
  }
  void part_p(double g2, Eval& o) const noexcept {
    const MaterialParams& p = m.params();
    const double H3 = 1.5 * p.k3;
    State1D& y = o.y;
    y.eps_p = yn.eps_p + d2 * g2;
    y.b = (yn.b + H3 * d2 * g2) / (1.0 + p.k4 * g2);
    o.b_g2 = (H3 * d2 - p.k4 * y.b) / (1.0 + p.k4 * g2);
    y.R = (yn.R + p.m * p.R1 * g2) / (1.0 + p.m * g2);
    o.R_g2 = p.m * (p.R1 - y.R) / (1.0 + p.m * g2);
  }
  void combine(double g1, double g2, Eval& o) const noexcept {
    const MaterialParams& p = m.params();
    State1D& y = o.y;
    const double nn = o.nn, dn = o.dn;
    const double rem = de - d1 * g1 - d2 * g2;
    y.stress = yn.stress + o.E * rem;
    o.s_g1 = (p.E_M - p.E_A) * dn * rem - o.E * d1;
    o.s_g2 = -o.E * d2;
    o.F1 = d1 * (y.stress - y.a) - ((1.0 - nn) * th.sigma_s + nn * th.sigma_f);
    o.F1_g1 = d1 * (o.s_g1 - o.a_g1) - (th.sigma_f - th.sigma_s) * dn;
    o.F1_g2 = d1 * o.s_g2;
    o.F2 = d2 * (y.stress - y.b) - th.sigma_y - y.R;
    o.F2_g1 = d2 * o.s_g1;
    o.F2_g2 = d2 * (o.s_g2 - o.b_g2) - o.R_g2;
  }
  void eval(double g1, double g2, Eval& o) const noexcept {
    part_tr(g1, o);
    part_p(g2, o);
    combine(g1, g2, o);
  }
};

enum class Mode { newton, fixed_point };

class BackwardEuler final : public PointIntegrator {
 public:
  BackwardEuler(const Model1D& m, const PointIntegratorOptions& o, Mode mode)
      : PointIntegrator(m), opts_(o), mode_(mode) {}
  std::string_view name() const noexcept override {
    return mode_ == Mode::newton ? "return-map" : "semi-implicit";
  }
  // The consistent tangent is computed on demand (the MPM rod never asks for it; it cost ~10% of
  // every inelastic call).
  double tangent() const noexcept override {
    if (!tangent_ready_) {
      tangent_ = consistent_tangent(last_);
      tangent_ready_ = true;
    }
    return tangent_;
  }

  void advance(State1D& y, double eps_dot, double dt, PointHint* hint) override {
    tangent_ready_ = true;
    if (elastic_trial(model_, stats_, y, eps_dot, dt, tangent_)) return;
    State1D w = y;
    int nsub = 1;
    if (opts_.fixed_step > 0.0) nsub = std::max(1, static_cast<int>(std::ceil(dt / opts_.fixed_step - 1e-9)));
    const double h = dt / nsub;
    substeps_left_ = std::max<long>(opts_.max_substeps, nsub);
    for (int k = 0; k < nsub; ++k) substep(w, eps_dot, h, 0);
    // (Finite: step() accepts only a finite state, and a step that fails is split or throws.)
    y = w;
    if (hint) hint->h_last = h;
  }

 private:
  void substep(State1D& y, double eps_dot, double h, int depth) {
    if (--substeps_left_ < 0)
      throw SolverError(std::string(name()), mode_ == Mode::newton ? "newton" : "fixed_point", -1,
                        "SUBSTEP_BUDGET", h,
                        fmt::format("the call needed more than solver.max_substeps = {} sub-steps "
                                    "({} iterations did not converge so far)",
                                    opts_.max_substeps, stats_.not_converged));
    if (step(y, eps_dot, h)) return;
    ++stats_.not_converged;
    if (depth >= 30)
      throw SolverError(std::string(name()), mode_ == Mode::newton ? "newton" : "fixed_point", -1,
                        "NOT_CONVERGED", h, "no convergence after 30 step halvings");
    substep(y, eps_dot, 0.5 * h, depth + 1);
    substep(y, eps_dot, 0.5 * h, depth + 1);
  }

  // One backward-Euler step; false (y unchanged) when the iteration did not converge.
  bool step(State1D& y, double eps_dot, double h) {
    const Model1D& m = model_;
    const MaterialParams& p = m.params();
    const Physics& ph = m.physics();
    Step s{m, y, eps_dot * h, h, m.thresholds_for(eps_dot)};
    const double trial = y.stress + m.modulus(y) * s.de;
    s.d1 = sgn(trial - y.a);
    s.d2 = sgn(trial - y.b);
    ++stats_.steps;
    Eval o;
    s.eval(0.0, 0.0, o);
    ++stats_.rhs_evals;
    const bool tr_allowed =
        ph.transformation && !(std::abs(y.eps_tr) >= p.eps_m && s.d1 * y.eps_tr > 0.0);
    bool act1 = tr_allowed && o.F1 > 0.0;
    bool act2 = ph.plasticity && o.F2 > 0.0;
    const double gcap = p.eps_m - s.d1 * y.eps_tr;  // |eps_tr| <= eps_m  <=>  g1 <= gcap
    bool capped = false;
    // Step 1, delta_0: the flow rates at the start of the step times h (zero at an onset).
    double g1 = 0.0, g2 = 0.0;
    if (act1 || act2) {
      double u1 = -1.0, u2 = -1.0;  // F(y_n) / Z: the inverted-form variable of the guess
      if (act1) {
        const Flow f = m.flow_tr(y, s.th);
        g1 = h * f.lambda;
        if (g1 > 0.5 * gcap) g1 = 0.5 * gcap;
        else if (f.lambda > 0.0 && p.n1 == 3.0) u1 = f.F / p.Z1;
      }
      if (act2) {
        const Flow f = m.flow_p(y, s.th);
        g2 = h * f.lambda;
        if (f.lambda > 0.0 && p.n2 == 3.0) u2 = f.F / p.Z2;
      }
      for (int pass = 0; pass < 4; ++pass) {
        if (capped) g1 = gcap;
        if (!act1 && !capped) g1 = 0.0;
        if (!act2) g2 = 0.0;
        // In the first pass o holds eval(0, 0): a single flow's solve finds the other flow's part
        // (at g = 0) there.
        const bool ok = mode_ == Mode::newton ? newton(s, act1, act2, g1, g2, o, u1, u2, pass == 0)
                                              : fixed_point(s, act1, act2, g1, g2, o, gcap);
        u1 = u2 = -1.0;  // a re-solve starts from the last multipliers
        if (!ok) return false;
        if (act1 && g1 > gcap) {
          capped = true;
          act1 = false;
          continue;
        }
        bool again = false;
        if (!act2 && ph.plasticity && o.F2 > 0.0) { act2 = true; again = true; }
        if (!act1 && !capped && tr_allowed && o.F1 > 0.0) { act1 = true; again = true; }
        if (!again) break;
        if (pass == 3) return false;
      }
      if (capped) o.y.eps_tr = std::copysign(p.eps_m, o.y.eps_tr);
    }
    if (!finite(o.y)) return false;
    if (mode_ == Mode::newton && (act1 || act2)) {
      last_ = {s.h, s.d1, s.d2, act1, act2, o.E, o.F1, o.F2, o.F1_g1, o.F1_g2, o.F2_g1, o.F2_g2,
               o.s_g1, o.s_g2};
      tangent_ready_ = false;
    } else {
      tangent_ = o.E;
      tangent_ready_ = true;
    }
    y = o.y;
    return true;
  }

  // Newton on r_i = g_i - h lambda_i(F_i) or, once the flow is stiff (h dlambda/dF |dF/dg| > 1),
  // on the inverted form r_i = F_i - Z_i u_i in the variable u_i = (g_i / (rate_ref h))^(1/n_i)
  // (= F_i / Z_i at the solution; g_i = rate_ref h u_i^n_i). u0 > 0 is a guess of u (e.g.
  // F(y_n) / Z), <= 0 when unknown. trial_in_o: o holds s.eval(0, 0).
  bool newton(const Step& s, bool act1, bool act2, double& g1, double& g2, Eval& o,
              double u0_1 = -1.0, double u0_2 = -1.0, bool trial_in_o = false) {
    const MaterialParams& p = model_.params();
    const double rh = p.rate_ref * s.h;
    const bool act[2] = {act1, act2};
    const double Z[2] = {p.Z1, p.Z2}, ne[2] = {p.n1, p.n2};
    double g[2] = {g1, g2};
    double u[2] = {u0_1, u0_2};  // valid when > 0 and consistent with g
    auto power = [](double x, double n) { return n == 3.0 ? x * x * x : std::pow(x, n); };
    // One active flow: the scalar iteration of newton_single (the 2x2 one below then handles
    // both flows active, or none).
    if (act1 != act2)
      return act1 ? newton_single<0>(s, g1, g2, o, u0_1, trial_in_o) : newton_single<1>(s, g2, g1, o, u0_2, trial_in_o);
    for (int it = 0; it < opts_.max_iters; ++it) {
      s.eval(g[0], g[1], o);
      ++stats_.rhs_evals;
      ++stats_.nonlin_iters;
      ++stats_.jac_evals;
      const double F[2] = {o.F1, o.F2};
      const double Fg[2][2] = {{o.F1_g1, o.F1_g2}, {o.F2_g1, o.F2_g2}};
      double r[2] = {0.0, 0.0}, J[2][2] = {{1.0, 0.0}, {0.0, 1.0}}, c[2] = {1.0, 1.0};
      bool stiff[2] = {false, false};
      double dl[2] = {0.0, 0.0};
      for (int i = 0; i < 2; ++i) {
        if (!act[i]) continue;
        double lam;
        Model1D::overstress(F[i], Z[i], ne[i], p.rate_ref, lam, dl[i]);
        stiff[i] = g[i] > 0.0 && s.h * dl[i] * std::abs(Fg[i][i]) > 1.0;
        if (stiff[i]) {
          if (!(u[i] > 0.0)) u[i] = ne[i] == 3.0 ? std::cbrt(g[i] / rh) : std::pow(g[i] / rh, 1.0 / ne[i]);
          c[i] = ne[i] * g[i] / u[i];  // dg/du
          r[i] = F[i] - Z[i] * u[i];
        } else {
          u[i] = -1.0;
          r[i] = g[i] - s.h * lam;
        }
      }
      for (int i = 0; i < 2; ++i) {
        if (!act[i]) continue;
        for (int j = 0; j < 2; ++j) {
          if (!act[j]) { J[i][j] = i == j ? 1.0 : 0.0; continue; }
          const double drdg = stiff[i] ? Fg[i][j] : (i == j ? 1.0 : 0.0) - s.h * dl[i] * Fg[i][j];
          J[i][j] = drdg * c[j];
        }
        if (stiff[i]) J[i][i] -= Z[i];
      }
      if (!act[0]) { J[0][0] = 1.0; J[0][1] = 0.0; J[1][0] = 0.0; }
      if (!act[1]) { J[1][1] = 1.0; J[1][0] = 0.0; J[0][1] = 0.0; }
      const double det = J[0][0] * J[1][1] - J[0][1] * J[1][0];
      if (!(std::abs(det) > 0.0) || !std::isfinite(det)) return false;
      const double dx[2] = {act[0] ? -(J[1][1] * r[0] - J[0][1] * r[1]) / det : 0.0,
                            act[1] ? -(J[0][0] * r[1] - J[1][0] * r[0]) / det : 0.0};
      // Converged when the Newton correction from this state is negligible: the state o
      // (evaluated at the current g) is then accepted without another evaluation.
      // Also converged when the correction moves the stress by less than 1e-12 of it (a few
      // thousand ulps): at a slow onset (the Fig. 10 precursor, F_tr ~ 0.01-1 MPa) the multiplier
      // is tiny and its relative accuracy is no longer what limits the state.
      const double g_stress = 1e-12 * std::abs(o.y.stress) / o.E;
      bool done = true;
      for (int i = 0; i < 2; ++i)
        if (act[i] && std::abs(dx[i] * c[i]) > std::max({opts_.iter_tol * g[i], g_stress, 1e-18}))
          done = false;
      if (done) {
        g1 = g[0];
        g2 = g[1];
        return true;
      }
      for (int i = 0; i < 2; ++i) {
        if (!act[i]) continue;
        if (stiff[i]) {
          // keep u positive (the inverted residual is monotone from either side)
          u[i] = u[i] + dx[i] > 0.0 ? u[i] + dx[i] : 0.5 * u[i];
          g[i] = rh * power(u[i], ne[i]);
        } else {
          g[i] = g[i] + dx[i] > 0.0 ? g[i] + dx[i] : 0.5 * g[i];
        }
        if (!std::isfinite(g[i])) return false;
      }
    }
    return false;
  }

  // newton() with one active flow I (0: transformation, 1: plasticity) and the other flow's
  // multiplier g_other fixed: the 2x2 system is then diagonal, and this is the same iteration
  // with the same arithmetic (the same iterates to the last bit) without the 2x2 bookkeeping,
  // and with the fixed flow's part of eval() computed once (Step::part_tr / part_p). It is the
  // common case: the rod's inelastic points mostly transform or flow plastically, not both.
  // trial_in_o: o holds s.eval(0, 0), whose part of the fixed flow at g_other = 0 is the one
  // needed (the same function of the same numbers: not computed again).
  template <int I>
  bool newton_single(const Step& s, double& gi, double g_other, Eval& o, double u0, bool trial_in_o) {
    const MaterialParams& p = model_.params();
    const double rh = p.rate_ref * s.h;
    const double Z = I == 0 ? p.Z1 : p.Z2, ne = I == 0 ? p.n1 : p.n2;
    auto power = [](double x, double n) { return n == 3.0 ? x * x * x : std::pow(x, n); };
    if (!(trial_in_o && g_other == 0.0)) {
      if constexpr (I == 0) s.part_p(g_other, o);
      else s.part_tr(g_other, o);
    }
    double g = gi, u = u0;
    // Safeguard (one active flow): the root of the scalar residual g - h lambda(F(g)) is
    // bracketed. Its sign tells on which side of the root g lies (it is increasing in g where
    // F decreases with g: lo < root < hi, lo = 0 at the start since F(0) > 0), and an update
    // that leaves (lo, hi) is replaced by the bisection of the bracket. Without it, after a
    // large elastic trial with a tiny Z (700 MPa, Z1 = 0.01 MPa, zero strain rate: the `split`
    // relaxation of cases/stiff_transformation.toml) the inverted-form update overshot far past
    // the threshold, the direct form halved g back below it, and the two cycled until the step
    // was halved 30 times.
    double lo = 0.0, hi = HUGE_VAL;
    for (int it = 0; it < opts_.max_iters; ++it) {
      if constexpr (I == 0) {
        s.part_tr(g, o);
        s.combine(g, g_other, o);
      } else {
        s.part_p(g, o);
        s.combine(g_other, g, o);
      }
      ++stats_.rhs_evals;
      ++stats_.nonlin_iters;
      ++stats_.jac_evals;
      const double F = I == 0 ? o.F1 : o.F2;
      const double Fg = I == 0 ? o.F1_g1 : o.F2_g2;
      double lam, dl;
      Model1D::overstress(F, Z, ne, p.rate_ref, lam, dl);
      if (g > s.h * lam) hi = std::min(hi, g);
      else lo = std::max(lo, g);
      const bool stiff = g > 0.0 && s.h * dl * std::abs(Fg) > 1.0;
      double r, c = 1.0;
      if (stiff) {
        if (!(u > 0.0)) u = ne == 3.0 ? std::cbrt(g / rh) : std::pow(g / rh, 1.0 / ne);
        c = ne * g / u;
        r = F - Z * u;
      } else {
        u = -1.0;
        r = g - s.h * lam;
      }
      const double drdg = stiff ? Fg : 1.0 - s.h * dl * Fg;
      double J = drdg * c;
      if (stiff) J -= Z;
      if (!(std::abs(J) > 0.0) || !std::isfinite(J)) return false;
      const double dx = -r / J;
      const double g_stress = 1e-12 * std::abs(o.y.stress) / o.E;
      if (!(std::abs(dx * c) > std::max({opts_.iter_tol * g, g_stress, 1e-18}))) {
        gi = g;
        return true;
      }
      if (stiff) {
        u = u + dx > 0.0 ? u + dx : 0.5 * u;
        g = rh * power(u, ne);
      } else {
        g = g + dx > 0.0 ? g + dx : 0.5 * g;
      }
      if (!(g > lo && g < hi) && hi < HUGE_VAL) {
        g = 0.5 * (lo + hi);
        u = -1.0;
      }
      if (!std::isfinite(g)) return false;
    }
    return false;
  }

  // The paper's iteration: Delta eps^(k+1) = h lambda(F(state^(k))) (Steps 2-7), eq. (46).
  bool fixed_point(const Step& s, bool act1, bool act2, double& g1, double& g2, Eval& o,
                   double gcap) {
    const MaterialParams& p = model_.params();
    double prev_diff = 0.0;
    for (int it = 0; it < opts_.max_iters; ++it) {
      s.eval(g1, g2, o);
      ++stats_.rhs_evals;
      ++stats_.nonlin_iters;
      // Safeguard: an iterate (k > 0) past a threshold (F_i <= 0 with the flow on) has
      // overshot the solution, which has F_i > 0; the iteration would only cycle through 0.
      if (it > 0 && ((act1 && !(o.F1 > 0.0)) || (act2 && !(o.F2 > 0.0)))) return false;
      double lam, dlam, n1 = g1, n2 = g2;
      if (act1) {
        Model1D::overstress(o.F1, p.Z1, p.n1, p.rate_ref, lam, dlam);
        n1 = s.h * lam;
      }
      if (act2) {
        Model1D::overstress(o.F2, p.Z2, p.n2, p.rate_ref, lam, dlam);
        n2 = s.h * lam;
      }
      if (!std::isfinite(n1) || !std::isfinite(n2)) return false;
      if (act1 && n1 > gcap) {
        // Past the remaining capacity. The point saturates within the step only if the flow
        // at the capacity still asks for more (g1 - h lambda_1(F_1(g1)) is increasing in g1,
        // so its root is then beyond gcap): the caller caps. Otherwise the iterate overshot
        // (a non-contracting step, h dlambda/dF E > 1): reject it and split the step. Taking
        // any iterate past gcap as saturation transformed the whole eps_m in one step at the
        // onset of a steep front (the Fig. 10 precursor relaxed below sigma_s).
        Eval oc;
        s.eval(gcap, g2, oc);
        ++stats_.rhs_evals;
        Model1D::overstress(oc.F1, p.Z1, p.n1, p.rate_ref, lam, dlam);
        if (!(s.h * lam >= gcap)) return false;
        g1 = n1;
        g2 = n2;
        return true;
      }
      // Safeguard: successive differences that grow mean the map does not contract here
      // (h dlambda/dF E > 1); the literal iteration would only run out of max_iters.
      const double diff = std::abs(n1 - g1) + std::abs(n2 - g2);
      if (it >= 2 && diff > prev_diff) return false;
      prev_diff = diff;
      const bool c1 = !act1 || (it > 0 && std::abs(n1 - g1) <= opts_.iter_tol * std::max(g1, 1e-300));
      const bool c2 = !act2 || (it > 0 && std::abs(n2 - g2) <= opts_.iter_tol * std::max(g2, 1e-300));
      g1 = n1;
      g2 = n2;
      if (c1 && c2) {
        s.eval(g1, g2, o);
        ++stats_.rhs_evals;
        return true;
      }
    }
    return false;
  }

  // d sigma_{n+1} / d eps_{n+1} at the converged solution (implicit function theorem on the
  // direct residuals r_i = g_i - h lambda_i(F_i)).
  // What the consistent tangent of the last inelastic step needs.
  struct TangentData {
    double h = 0.0, d1 = 1.0, d2 = 1.0;
    bool act1 = false, act2 = false;
    double E = 0.0, F1 = 0.0, F2 = 0.0, F1_g1 = 0.0, F1_g2 = 0.0, F2_g1 = 0.0, F2_g2 = 0.0;
    double s_g1 = 0.0, s_g2 = 0.0;
  };

  double consistent_tangent(const TangentData& o) const noexcept {
    const MaterialParams& p = model_.params();
    const bool act1 = o.act1, act2 = o.act2;
    const TangentData& s = o;
    double l1 = 0, dl1 = 0, l2 = 0, dl2 = 0;
    if (act1) Model1D::overstress(o.F1, p.Z1, p.n1, p.rate_ref, l1, dl1);
    if (act2) Model1D::overstress(o.F2, p.Z2, p.n2, p.rate_ref, l2, dl2);
    double J[2][2] = {{1.0, 0.0}, {0.0, 1.0}}, b[2] = {0.0, 0.0};
    if (act1) {
      J[0][0] = 1.0 - s.h * dl1 * o.F1_g1;
      J[0][1] = -s.h * dl1 * o.F1_g2;
      b[0] = s.h * dl1 * s.d1 * o.E;  // -dr_1 / d(de)
    }
    if (act2) {
      J[1][0] = -s.h * dl2 * o.F2_g1;
      J[1][1] = 1.0 - s.h * dl2 * o.F2_g2;
      b[1] = s.h * dl2 * s.d2 * o.E;
    }
    if (!act1) J[1][0] = 0.0;
    if (!act2) J[0][1] = 0.0;
    const double det = J[0][0] * J[1][1] - J[0][1] * J[1][0];
    if (!(std::abs(det) > 0.0)) return o.E;
    const double dg1 = (J[1][1] * b[0] - J[0][1] * b[1]) / det;
    const double dg2 = (J[0][0] * b[1] - J[1][0] * b[0]) / det;
    return o.E + o.s_g1 * dg1 + o.s_g2 * dg2;
  }

  PointIntegratorOptions opts_;
  long substeps_left_ = 0;
  Mode mode_;
  mutable double tangent_ = 0.0;
  mutable bool tangent_ready_ = true;
  TangentData last_;
};

}  // namespace

std::unique_ptr<PointIntegrator> make_return_map(const Model1D& m,
                                                 const PointIntegratorOptions& o) {
  return std::make_unique<BackwardEuler>(m, o, Mode::newton);
}
std::unique_ptr<PointIntegrator> make_semi_implicit(const Model1D& m,
                                                    const PointIntegratorOptions& o) {
  return std::make_unique<BackwardEuler>(m, o, Mode::fixed_point);
}

}  // namespace smawave::detail
