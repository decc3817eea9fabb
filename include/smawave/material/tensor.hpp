#pragma once
// The full tensor form of the NiTi model (Cui et al. 2018, eqs. 9b, 10, 17-23, 30-34), used to
// verify the 1D reduction of Model1D (tests/material/test_tensor.cpp). Not a hot path.
//
//   sigma_dot   = C(n) : (eps_dot - eps_tr_dot - eps_p_dot),  C(n) = (1-n) C_A + n C_M   (9b, 10)
//   eps_tr_dot  = lambda_1 (3/2) (s - A') / sigma_eq_tr                                  (23a)
//   A_dot       = k1 eps_tr_dot - k2 eps_eq_tr_dot A,   eps_eq_tr_dot = sqrt(2/3 e:e)    (23b)
//   eps_p_dot   = lambda_2 (3/2) (s - B') / sigma_eq_p                                   (34a)
//   B_dot       = k3 eps_p_dot - k4 eps_eq_p_dot B,     R_dot = m (R1 - R) eps_eq_p_dot  (34b, 33)
//   sigma_eq    = sqrt(3/2 (s - A'):(s - A')),  n = sqrt(2/3 eps_tr:eps_tr) / eps_m      (19, 20)
// with lambda_i = rate_ref <F_i/Z_i>^n_i from the same Model1D helpers, and the same n = 1
// rule: no transformation flow that increases eps_eq_tr once n = 1.
#include <Eigen/Dense>

#include "smawave/material/model.hpp"

namespace smawave {

using Matrix3 = Eigen::Matrix3d;

struct TensorState {
  Matrix3 stress = Matrix3::Zero();  // Pa
  Matrix3 eps_tr = Matrix3::Zero();
  Matrix3 A = Matrix3::Zero();       // Pa, generalized force of transformation (deviatoric)
  Matrix3 eps_p = Matrix3::Zero();
  Matrix3 B = Matrix3::Zero();       // Pa
  double R = 0.0;                    // Pa
};

class TensorModel {
 public:
  TensorModel(const MaterialParams& p, const Physics& phys) : m_(p, phys) {}
  const Model1D& model1d() const noexcept { return m_; }

  double n(const TensorState& y) const noexcept;
  // C(n) : e for the Voigt mix of two isotropic stiffnesses (E_A, nu_A), (E_M, nu_M).
  Matrix3 stiffness_apply(double n, const Matrix3& e) const noexcept;
  // Rates for a prescribed total strain-rate tensor; `rate` is the scalar strain rate used by
  // the thresholds when RateSource::local.
  void rates(const TensorState& y, const Matrix3& eps_dot, double rate, TensorState& d) const;
  // Uniaxial stress: axial strain rate prescribed, the other strain-rate components solved so
  // that every stress rate except the axial one vanishes. eps_dot_out receives the total rate.
  void uniaxial_rates(const TensorState& y, double eps_dot_11, TensorState& d,
                      Matrix3* eps_dot_out = nullptr) const;

 private:
  void inelastic(const TensorState& y, double rate, TensorState& d) const;
  Model1D m_;
};

}  // namespace smawave
