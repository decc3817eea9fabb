// Tensor form of the NiTi model; see include/smawave/material/tensor.hpp.
#include "smawave/material/tensor.hpp"

#include <algorithm>
#include <cmath>

namespace smawave {

namespace {
Matrix3 dev(const Matrix3& t) { return t - (t.trace() / 3.0) * Matrix3::Identity(); }
double ddot(const Matrix3& a, const Matrix3& b) { return (a.array() * b.array()).sum(); }
}  // namespace

double TensorModel::n(const TensorState& y) const noexcept {
  const double eq = std::sqrt(2.0 / 3.0 * ddot(y.eps_tr, y.eps_tr));
  return std::clamp(eq / m_.params().eps_m, 0.0, 1.0);
}

Matrix3 TensorModel::stiffness_apply(double nn, const Matrix3& e) const noexcept {
  const auto& p = m_.params();
  auto lame = [](double E, double nu, double& mu, double& la) {
    mu = E / (2.0 * (1.0 + nu));
    la = E * nu / ((1.0 + nu) * (1.0 - 2.0 * nu));
  };
  double muA, laA, muM, laM;
  lame(p.E_A, p.nu_A, muA, laA);
  lame(p.E_M, p.nu_M, muM, laM);
  const double mu = (1.0 - nn) * muA + nn * muM;  // eq. (10), Voigt mix of the tensors
  const double la = (1.0 - nn) * laA + nn * laM;
  return 2.0 * mu * e + la * e.trace() * Matrix3::Identity();
}

void TensorModel::inelastic(const TensorState& y, double rate, TensorState& d) const {
  const auto& p = m_.params();
  const auto& ph = m_.physics();
  const Thresholds th = m_.thresholds_for(rate);
  const Matrix3 s = dev(y.stress);
  d.eps_tr.setZero();
  d.A.setZero();
  d.eps_p.setZero();
  d.B.setZero();
  d.R = 0.0;
  if (ph.transformation) {
    const Matrix3 X = s - dev(y.A);
    const double seq = std::sqrt(1.5 * ddot(X, X));
    const double nn = n(y);
    const double F = seq - ((1.0 - nn) * th.sigma_s + nn * th.sigma_f);  // eq. (19), (21)
    const double eq_tr = std::sqrt(2.0 / 3.0 * ddot(y.eps_tr, y.eps_tr));
    const bool blocked = eq_tr >= p.eps_m && ddot(y.eps_tr, X) > 0.0;
    double lam = 0.0, dl = 0.0;
    if (!blocked && seq > 0.0) Model1D::overstress(F, p.Z1, p.n1, p.rate_ref, lam, dl);
    if (lam > 0.0) {
      d.eps_tr = lam * 1.5 * X / seq;                                   // eq. (23a)
      const double eq_dot = std::sqrt(2.0 / 3.0 * ddot(d.eps_tr, d.eps_tr));  // = lam
      d.A = p.k1 * d.eps_tr - p.k2 * eq_dot * y.A;                      // eq. (23b)
    }
  }
  if (ph.plasticity) {
    const Matrix3 X = s - dev(y.B);
    const double seq = std::sqrt(1.5 * ddot(X, X));
    const double F = seq - th.sigma_y - y.R;  // eq. (32)
    double lam = 0.0, dl = 0.0;
    if (seq > 0.0) Model1D::overstress(F, p.Z2, p.n2, p.rate_ref, lam, dl);
    if (lam > 0.0) {
      d.eps_p = lam * 1.5 * X / seq;                                    // eq. (34a)
      const double eq_dot = std::sqrt(2.0 / 3.0 * ddot(d.eps_p, d.eps_p));
      d.B = p.k3 * d.eps_p - p.k4 * eq_dot * y.B;                       // eq. (34b)
      d.R = p.m * (p.R1 - y.R) * eq_dot;                                // eq. (33)
    }
  }
}

void TensorModel::rates(const TensorState& y, const Matrix3& eps_dot, double rate,
                        TensorState& d) const {
  inelastic(y, rate, d);
  d.stress = stiffness_apply(n(y), eps_dot - d.eps_tr - d.eps_p);
}

void TensorModel::uniaxial_rates(const TensorState& y, double eps_dot_11, TensorState& d,
                                 Matrix3* eps_dot_out) const {
  inelastic(y, std::abs(eps_dot_11), d);
  const Matrix3 in = d.eps_tr + d.eps_p;
  // Unknown total strain rates: all but (0,0). The stress rate is linear in them: solve the
  // 5 independent conditions sigma_dot_ij = 0, (i,j) != (0,0), with the map built column by
  // column (no assumption of isotropy or transverse symmetry).
  const double nn = n(y);
  Matrix3 base = -in;
  base(0, 0) += eps_dot_11;
  const Matrix3 r0 = stiffness_apply(nn, base);
  // independent unknowns: (1,1), (2,2), (0,1), (0,2), (1,2)
  const int idx[5][2] = {{1, 1}, {2, 2}, {0, 1}, {0, 2}, {1, 2}};
  Eigen::Matrix<double, 5, 5> M;
  Eigen::Matrix<double, 5, 1> rhs;
  for (int c = 0; c < 5; ++c) {
    Matrix3 unit = Matrix3::Zero();
    unit(idx[c][0], idx[c][1]) = 1.0;
    unit(idx[c][1], idx[c][0]) = 1.0;
    const Matrix3 col = stiffness_apply(nn, unit);
    for (int r = 0; r < 5; ++r) M(r, c) = col(idx[r][0], idx[r][1]);
  }
  for (int r = 0; r < 5; ++r) rhs(r) = -r0(idx[r][0], idx[r][1]);
  const Eigen::Matrix<double, 5, 1> x = M.partialPivLu().solve(rhs);
  Matrix3 e = base;
  for (int c = 0; c < 5; ++c) {
    e(idx[c][0], idx[c][1]) += x(c);
    if (idx[c][0] != idx[c][1]) e(idx[c][1], idx[c][0]) += x(c);
  }
  d.stress = stiffness_apply(nn, e);
  if (eps_dot_out) *eps_dot_out = e + in;
}

}  // namespace smawave
