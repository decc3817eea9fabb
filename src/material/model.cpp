// The 1D uniaxial-stress NiTi model of Cui et al. (Materials 2018) as a rate system.
//
//   sigma_dot  = E(n) (eps_dot - eps_tr_dot - eps_p_dot)          eqs. (10), (40b)
//   eps_tr_dot = lambda_1 d1,  d1 = sign(sigma - a)               eqs. (18), (19), (23a)
//   a_dot      = (3/2) k1 eps_tr_dot - k2 lambda_1 a              eq. (23b), a = (3/2) A_11
//   eps_p_dot  = lambda_2 d2,  d2 = sign(sigma - b)               eqs. (31), (32), (34a)
//   b_dot      = (3/2) k3 eps_p_dot - k4 lambda_2 b               eq. (34b), b = (3/2) B_11
//   R_dot      = m (R1 - R) lambda_2                              eq. (33)
//   lambda_i   = rate_ref <F_i / Z_i>^n_i
//   F_tr = |sigma - a| - [(1-n) sigma_s + n sigma_f],  n = |eps_tr| / eps_m in [0, 1]
//   F_p  = |sigma - b| - sigma_y - R
// The axial reduction (a = 3/2 of the axial component of the deviatoric back stress, and
// |eps_tr_dot| = equivalent transformation strain rate) is derived in docs/model.md and
// checked against the tensor form (tests/material/test_tensor.cpp).
#include "smawave/material/model.hpp"

#include <algorithm>
#include <cmath>

namespace smawave {

namespace {
constexpr double sgn(double x) noexcept { return x < 0.0 ? -1.0 : 1.0; }
}  // namespace

std::string_view stage_name(Stage s) noexcept {
  switch (s) {
    case Stage::austenite_elastic: return "austenite_elastic";
    case Stage::transformation: return "transformation";
    case Stage::martensite_elastic: return "martensite_elastic";
    case Stage::plastic: return "plastic";
    case Stage::mixed: return "mixed";
  }
  return "unknown";
}

Model1D::Model1D(const MaterialParams& p, const Physics& phys) : p_(p), phys_(phys) {
  nominal_ = thresholds(std::abs(p_.nominal_strain_rate));
  const double H1 = 1.5 * p_.k1, H3 = 1.5 * p_.k3, HR = p_.m * p_.R1;
  u_a_ = H1 > 0.0 ? 0.5 / H1 : 0.0;
  u_b_ = H3 > 0.0 ? 0.5 / H3 : 0.0;
  u_R_ = HR > 0.0 ? 0.5 / HR : 0.0;
}

Thresholds Model1D::thresholds(double strain_rate) const noexcept {
  double fs = 1.0, ff = 1.0, fy = 1.0;
  if (phys_.rate_dependence) {
    // Below the reference rate the logarithm would lower the thresholds without bound; the
    // paper's rates are all far above eps_dot_0, so the rate is floored at eps_dot_0.
    const double r = std::max(std::abs(strain_rate), p_.ref_strain_rate) / p_.ref_strain_rate;
    fs = 1.0 + p_.C1 * std::log(r);  // eq. (22a)
    ff = 1.0 + p_.C2 * r;            // eq. (22b), linear in the rate as printed
    fy = 1.0 + p_.C3 * std::log(r);  // C3 on sigma_y (docs/model.md)
  }
  const double dT = p_.temperature - p_.T0;
  const double m1 = p_.C_A / p_.sigma_s0_tr;
  const double m2 = p_.C_M / p_.sigma_f0_tr;
  Thresholds th;
  th.sigma_s = p_.sigma_s0_tr * fs * (1.0 + m1 * dT);
  th.sigma_f = p_.sigma_f0_tr * ff * (1.0 + m2 * dT);
  th.sigma_y = p_.sigma_y0_p * fy;
  return th;
}

bool Model1D::elastic(const State1D& y, double eps_dot) const noexcept {
  if (phys_.elastic()) return true;
  const Thresholds th = thresholds_for(eps_dot);
  return flow_tr(y, th).lambda == 0.0 && flow_p(y, th).lambda == 0.0;
}

void Model1D::rates(const State1D& y, double eps_dot, State1D& d) const noexcept {
  const double E = modulus(y);
  if (phys_.elastic()) {
    d = State1D{};
    d.stress = E * eps_dot;
    return;
  }
  const Thresholds th = thresholds_for(eps_dot);
  const Flow t = flow_tr(y, th);
  const Flow p = flow_p(y, th);
  d.eps_tr = t.lambda * t.dir;
  d.a = 1.5 * p_.k1 * d.eps_tr - p_.k2 * t.lambda * y.a;
  d.eps_p = p.lambda * p.dir;
  d.b = 1.5 * p_.k3 * d.eps_p - p_.k4 * p.lambda * y.b;
  d.R = p_.m * (p_.R1 - y.R) * p.lambda;
  d.stress = E * (eps_dot - d.eps_tr - d.eps_p);
}

void Model1D::jacobian(const State1D& y, double eps_dot, Jacobian6& J) const noexcept {
  for (auto& row : J) row.fill(0.0);
  enum { S = 0, TR = 1, A = 2, P = 3, B = 4, R = 5 };
  const double E = modulus(y);
  if (phys_.elastic()) return;
  const Thresholds th = thresholds_for(eps_dot);
  const Flow t = flow_tr(y, th);
  const Flow p = flow_p(y, th);
  // dn/d eps_tr: zero where n is clamped.
  const double ae = std::abs(y.eps_tr);
  const double dn = (ae > 0.0 && ae < p_.eps_m) ? sgn(y.eps_tr) / p_.eps_m : 0.0;

  // Transformation: F_tr = |sigma - a| - sigma_s(n).
  std::array<double, 6> dF1{};
  dF1[S] = t.dir;
  dF1[A] = -t.dir;
  dF1[TR] = -(th.sigma_f - th.sigma_s) * dn;
  // Plasticity: F_p = |sigma - b| - sigma_y - R.
  std::array<double, 6> dF2{};
  dF2[S] = p.dir;
  dF2[B] = -p.dir;
  dF2[R] = -1.0;

  std::array<double, 6> dtr{}, dp{};
  for (int j = 0; j < 6; ++j) {
    dtr[j] = t.dir * t.dlambda_dF * dF1[j];
    dp[j] = p.dir * p.dlambda_dF * dF2[j];
    J[TR][j] = dtr[j];
    J[A][j] = (1.5 * p_.k1 * t.dir - p_.k2 * y.a) * t.dlambda_dF * dF1[j];
    J[P][j] = dp[j];
    J[B][j] = (1.5 * p_.k3 * p.dir - p_.k4 * y.b) * p.dlambda_dF * dF2[j];
    J[R][j] = p_.m * (p_.R1 - y.R) * p.dlambda_dF * dF2[j];
    J[S][j] = -E * (dtr[j] + dp[j]);
  }
  J[A][A] -= p_.k2 * t.lambda;
  J[B][B] -= p_.k4 * p.lambda;
  J[R][R] -= p_.m * p.lambda;
  const double rate_el = eps_dot - t.lambda * t.dir - p.lambda * p.dir;
  J[S][TR] += (p_.E_M - p_.E_A) * dn * rate_el;
}

Stage Model1D::stage(const State1D& y, double eps_dot) const noexcept {
  bool tr = false, pl = false;
  if (!phys_.elastic()) {
    const Thresholds th = thresholds_for(eps_dot);
    tr = flow_tr(y, th).lambda > 0.0;
    pl = flow_p(y, th).lambda > 0.0;
  }
  if (tr && pl) return Stage::mixed;
  if (tr) return Stage::transformation;
  if (pl) return Stage::plastic;
  // Elastic: martensite once the transformation is complete, austenite otherwise (also for a
  // partly transformed point that is unloading: the model has no reverse transformation).
  return n(y) >= 1.0 ? Stage::martensite_elastic : Stage::austenite_elastic;
}

namespace {
// x / h for the quadratic energy terms x = q^2 / h; 0 where the modulus h is 0 (then q stays 0).
inline double over(double x, double h) noexcept { return h > 0.0 ? x / h : 0.0; }
}  // namespace

namespace {
// The dissipation of dissipation_rate() from the flows at y.
double dissipation_of(const MaterialParams& p_, const State1D& y, const Flow& t, const Flow& p) noexcept;
}  // namespace

void Model1D::energy_rates(const State1D& y, double eps_dot, double& D, double& H) const noexcept {
  D = H = 0.0;
  if (phys_.elastic()) return;
  const Thresholds th = thresholds_for(eps_dot);
  const Flow t = flow_tr(y, th);
  const Flow p = flow_p(y, th);
  D = dissipation_of(p_, y, t, p);
  const double ae = std::abs(y.eps_tr);
  if (!(ae > 0.0 && ae < p_.eps_m)) return;
  // hypoelastic_power() with the same flow: d eps_tr / dt = lambda_1 dir_1 (rates()).
  const double n_dot = sgn(y.eps_tr) * (t.lambda * t.dir) / p_.eps_m;
  const double E = modulus(y);
  H = y.stress * y.stress * (p_.E_M - p_.E_A) * n_dot / (2.0 * E * E);
}

double Model1D::dissipation_rate(const State1D& y, double eps_dot) const noexcept {
  if (phys_.elastic()) return 0.0;
  const Thresholds th = thresholds_for(eps_dot);
  const Flow t = flow_tr(y, th);
  const Flow p = flow_p(y, th);
  return dissipation_of(p_, y, t, p);
}

namespace {
double dissipation_of(const MaterialParams& p_, const State1D& y, const Flow& t, const Flow& p) noexcept {
  // With a = H1 alpha (H1 = 3/2 k1) and stored energy a^2 / (2 H1), the intrinsic dissipation
  // of eq. (12) is (sigma - a) eps_tr_dot + (k2 / H1) lambda_1 a^2 >= 0; with R = m R1 r and
  // stored R^2 / (2 m R1), eq. (25) gives (sigma - b) eps_p_dot + (k4 / H3) lambda_2 b^2
  // - R lambda_2 + R^2 lambda_2 / R1 (>= 0 because |sigma - b| > sigma_y + R when flowing).
  // A zero hardening modulus (k1 = 0, k3 = 0, R1 = 0: a bilinear verification material) keeps
  // its back stress or R at zero, and its term is zero, not 0/0.
  const double H1 = 1.5 * p_.k1, H3 = 1.5 * p_.k3;
  double D = 0.0;
  if (t.lambda > 0.0)
    D += t.lambda * (std::abs(y.stress - y.a) + p_.k2 * over(y.a * y.a, H1));
  if (p.lambda > 0.0)
    D += p.lambda * (std::abs(y.stress - y.b) + p_.k4 * over(y.b * y.b, H3) - y.R +
                     over(y.R * y.R, p_.R1));
  return D;
}
}  // namespace

double Model1D::stored_energy(const State1D& y) const noexcept { return stored_energy(y, modulus(y)); }

double Model1D::hypoelastic_power(const State1D& y, double eps_dot) const noexcept {
  const double ae = std::abs(y.eps_tr);
  if (!(ae > 0.0 && ae < p_.eps_m) || phys_.elastic()) return 0.0;
  State1D d;
  rates(y, eps_dot, d);
  const double n_dot = sgn(y.eps_tr) * d.eps_tr / p_.eps_m;
  const double E = modulus(y);
  return y.stress * y.stress * (p_.E_M - p_.E_A) * n_dot / (2.0 * E * E);
}

}  // namespace smawave
