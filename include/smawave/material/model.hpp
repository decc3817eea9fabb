#pragma once
// The 1D uniaxial-stress form of the NiTi model as a rate system (the model gives rates and
// never steps). State y = (sigma, eps_tr, a, eps_p, b, R), all SI (Pa or -).
//
//   sigma_dot  = E(n) (eps_dot - eps_tr_dot - eps_p_dot)           eqs. (10), (40b)
//   eps_tr_dot = rate_ref <F_tr/Z1>^n1 sign(sigma - a)             eqs. (18), (19), (23a)
//   a_dot      = (3/2) k1 eps_tr_dot - k2 |eps_tr_dot| a           eq. (23b), axial component
//   eps_p_dot  = rate_ref <F_p/Z2>^n2 sign(sigma - b)              eqs. (31), (32), (34a)
//   b_dot      = (3/2) k3 eps_p_dot - k4 |eps_p_dot| b             eq. (34b)
//   R_dot      = m (R1 - R) |eps_p_dot|                            eq. (33)
// with F_tr = |sigma - a| - sigma_s(n), n = |eps_tr| / eps_m in [0, 1], and
//      F_p  = |sigma - b| - sigma_y - R. See docs/model.md for every reading of the paper.
#include <algorithm>
#include <array>
#include <cmath>
#include <string_view>

#include "smawave/material/params.hpp"

namespace smawave {

struct State1D {
  double stress = 0.0;  // Pa
  double eps_tr = 0.0;  // transformation strain (axial)
  double a = 0.0;       // Pa, axial back stress of transformation (stress units)
  double eps_p = 0.0;   // plastic strain (axial)
  double b = 0.0;       // Pa, axial back stress of plasticity
  double R = 0.0;       // Pa, isotropic hardening
  static constexpr int size = 6;
  std::array<double, 6> pack() const noexcept { return {stress, eps_tr, a, eps_p, b, R}; }
  static State1D unpack(const double* v) noexcept { return {v[0], v[1], v[2], v[3], v[4], v[5]}; }
  void store(double* v) const noexcept {
    v[0] = stress; v[1] = eps_tr; v[2] = a; v[3] = eps_p; v[4] = b; v[5] = R;
  }
};

enum class Stage { austenite_elastic, transformation, martensite_elastic, plastic, mixed };
std::string_view stage_name(Stage s) noexcept;

using Jacobian6 = std::array<std::array<double, 6>, 6>;  // J[i][j] = d f_i / d y_j

// Thresholds at a given strain rate (eqs. 22a,b, C3) and the scene's temperature.
struct Thresholds {
  double sigma_s = 0.0;  // Pa
  double sigma_f = 0.0;  // Pa
  double sigma_y = 0.0;  // Pa
};

// One overstress flow at a state: lambda_dot = rate_ref <F/Z>^n (eqs. 18, 31), its derivative
// with respect to F, and the flow direction sign(sigma - back stress). lambda = 0 when the flow
// is switched off, F <= 0, or (transformation) n = 1 and the flow would increase |eps_tr|.
struct Flow {
  double F = 0.0;          // Pa, overstress
  double lambda = 0.0;     // 1/s
  double dlambda_dF = 0.0; // 1/(Pa s)
  double dir = 1.0;        // +-1
};

class Model1D {
 public:
  Model1D(const MaterialParams& p, const Physics& phys);
  const MaterialParams& params() const noexcept { return p_; }
  const Physics& physics() const noexcept { return phys_; }

  double n(const State1D& y) const noexcept;          // martensite fraction in [0, 1]
  double modulus(const State1D& y) const noexcept;    // E(n), eq. (10)
  Thresholds thresholds(double strain_rate) const noexcept;
  // Overstresses F_tr and F_p (Pa) at the given thresholds; positive means flowing.
  double F_tr(const State1D& y, const Thresholds& th) const noexcept;
  double F_p(const State1D& y, const Thresholds& th) const noexcept;
  // True when neither active flow is on (F <= 0 or flow switched off, n at its limit):
  // the point is elastic and no ODE solver needs to be called.
  bool elastic(const State1D& y, double eps_dot) const noexcept;

  // The elastic trial of the point integrators: advances y exactly by the elastic increment
  // eps_dot dt and returns true when neither flow is active at the start nor at the end (the
  // elastic domain is convex in sigma at fixed internal variables, so none is active between);
  // otherwise leaves y unchanged and returns false. Same switching rules as flow_tr / flow_p.
  inline bool elastic_step(State1D& y, double eps_dot, double dt, double& E) const noexcept;

  // dy/dt for a prescribed total strain rate eps_dot (1/s).
  void rates(const State1D& y, double eps_dot, State1D& dydt) const noexcept;
  // Analytic Jacobian d(dy/dt)/dy at fixed eps_dot.
  void jacobian(const State1D& y, double eps_dot, Jacobian6& J) const noexcept;
  Stage stage(const State1D& y, double eps_dot) const noexcept;

  // Thresholds that rates() uses at the total strain rate eps_dot: the cached nominal ones
  // (RateSource::nominal) or those at |eps_dot| (RateSource::local).
  Thresholds thresholds_for(double eps_dot) const noexcept;
  Flow flow_tr(const State1D& y, const Thresholds& th) const noexcept;
  Flow flow_p(const State1D& y, const Thresholds& th) const noexcept;
  // Overstress law rate_ref <F/Z>^n and its derivative (exact integer powers when n is 1..4).
  static inline void overstress(double F, double Z, double nexp, double rate_ref,
                                double& lambda, double& dlambda_dF) noexcept;
  // Power lost by the hypoelastic law when E changes with n: sigma eps_dot = d(stored)/dt +
  // dissipation_rate + hypoelastic_power, hypoelastic_power = sigma^2 E'(n) n_dot / (2 E^2)
  // (<= 0 during forward transformation since E_M < E_A). See docs/model.md.
  double hypoelastic_power(const State1D& y, double eps_dot) const noexcept;
  // Rate of dissipation sigma eps_in_dot - (back-stress and hardening power) (W/m^3), eqs. (12), (25).
  double dissipation_rate(const State1D& y, double eps_dot) const noexcept;
  // Both of the above from one evaluation of the thresholds and flows (the same values).
  void energy_rates(const State1D& y, double eps_dot, double& dissipation,
                    double& hypoelastic) const noexcept;
  // Stored (free) energy density (J/m^3): elastic plus back-stress and hardening parts.
  double stored_energy(const State1D& y) const noexcept;
  // The same with the point's modulus E = modulus(y) already at hand.
  inline double stored_energy(const State1D& y, double E) const noexcept;

 private:
  MaterialParams p_;
  Physics phys_;
  Thresholds nominal_;  // thresholds at the nominal strain rate
  // stored_energy()'s coefficients of a^2, b^2, R^2: 1 / (2 H) (0 where the modulus H is 0).
  double u_a_ = 0.0, u_b_ = 0.0, u_R_ = 0.0;
};

inline void Model1D::overstress(double F, double Z, double nexp, double rate_ref,
                                double& lambda, double& dlambda_dF) noexcept {
  if (!(F > 0.0)) {
    lambda = 0.0;
    dlambda_dF = 0.0;
    return;
  }
  const double x = F / Z;
  double xn1;  // x^(n-1), exact for the integer exponents
  if (nexp == 3.0) xn1 = x * x;
  else if (nexp == 2.0) xn1 = x;
  else if (nexp == 1.0) xn1 = 1.0;
  else if (nexp == 4.0) xn1 = x * x * x;
  else xn1 = std::pow(x, nexp - 1.0);
  lambda = rate_ref * xn1 * x;
  dlambda_dF = rate_ref * nexp * xn1 / Z;
}

// The small evaluations every integrator and the rods call per point and step, inline.
inline double Model1D::n(const State1D& y) const noexcept {
  return std::clamp(std::abs(y.eps_tr) / p_.eps_m, 0.0, 1.0);
}

inline double Model1D::modulus(const State1D& y) const noexcept {
  const double nn = n(y);
  return (1.0 - nn) * p_.E_A + nn * p_.E_M;
}

inline double Model1D::stored_energy(const State1D& y, double E) const noexcept {
  // The back-stress and hardening parts a^2 / (2 H1) + b^2 / (2 H3) + R^2 / (2 m R1) with their
  // reciprocal moduli, inlined (the cell mix calls this four times per cell and step: out of
  // line, Fig. 10 at 2000 cells took 0.995 s on two threads instead of 0.962 s).
  return 0.5 * y.stress * y.stress / E + u_a_ * y.a * y.a + u_b_ * y.b * y.b + u_R_ * y.R * y.R;
}

inline Thresholds Model1D::thresholds_for(double eps_dot) const noexcept {
  return p_.rate_source == RateSource::local ? thresholds(eps_dot) : nominal_;
}

inline double Model1D::F_tr(const State1D& y, const Thresholds& th) const noexcept {
  const double nn = n(y);
  return std::abs(y.stress - y.a) - ((1.0 - nn) * th.sigma_s + nn * th.sigma_f);
}

inline double Model1D::F_p(const State1D& y, const Thresholds& th) const noexcept {
  return std::abs(y.stress - y.b) - th.sigma_y - y.R;
}

inline Flow Model1D::flow_tr(const State1D& y, const Thresholds& th) const noexcept {
  Flow f;
  f.dir = y.stress - y.a < 0.0 ? -1.0 : 1.0;
  f.F = F_tr(y, th);
  if (!phys_.transformation) return f;
  // Saturation: at n = 1 the flow may not increase |eps_tr| (docs/model.md: n confined to [0,1]).
  if (std::abs(y.eps_tr) >= p_.eps_m && f.dir * y.eps_tr > 0.0) return f;
  overstress(f.F, p_.Z1, p_.n1, p_.rate_ref, f.lambda, f.dlambda_dF);
  return f;
}

inline Flow Model1D::flow_p(const State1D& y, const Thresholds& th) const noexcept {
  Flow f;
  f.dir = y.stress - y.b < 0.0 ? -1.0 : 1.0;
  f.F = F_p(y, th);
  if (!phys_.plasticity) return f;
  overstress(f.F, p_.Z2, p_.n2, p_.rate_ref, f.lambda, f.dlambda_dF);
  return f;
}

inline bool Model1D::elastic_step(State1D& y, double eps_dot, double dt,
                                  double& E) const noexcept {
  const double ae = y.eps_tr < 0.0 ? -y.eps_tr : y.eps_tr;
  const double nn = ae >= p_.eps_m ? 1.0 : ae / p_.eps_m;
  E = (1.0 - nn) * p_.E_A + nn * p_.E_M;
  const double s1 = y.stress + E * eps_dot * dt;
  if (phys_.elastic()) {
    y.stress = s1;
    return true;
  }
  const Thresholds th = p_.rate_source == RateSource::local ? thresholds(eps_dot) : nominal_;
  if (phys_.transformation) {
    const double lim = (1.0 - nn) * th.sigma_s + nn * th.sigma_f;
    const bool sat = ae >= p_.eps_m;
    auto quiet = [&](double s) {
      const double x = s - y.a;
      const double dir = x < 0.0 ? -1.0 : 1.0;
      return (x < 0.0 ? -x : x) - lim <= 0.0 || (sat && dir * y.eps_tr > 0.0);
    };
    if (!quiet(y.stress) || !quiet(s1)) return false;
  }
  if (phys_.plasticity) {
    const double lim = th.sigma_y + y.R;
    auto quiet = [&](double s) {
      const double x = s - y.b;
      return (x < 0.0 ? -x : x) - lim <= 0.0;
    };
    if (!quiet(y.stress) || !quiet(s1)) return false;
  }
  y.stress = s1;
  return true;
}

}  // namespace smawave
