#pragma once
// Backbone sigma(eps) of the NiTi rod for monotone loading, and its piecewise-linear
// approximation (the "polygon") on which the front-tracking reference works.
//
// Rate-independent limit (closed form, monotone tension; compression by symmetry):
//   austenite elastic   sigma = E_A eps                          up to sigma_s
//   transformation      (consistency F_tr = 0, n = eps_tr / eps_m, hypoelastic law)
//       sigma(eps_tr) = sigma_s + n (sigma_f - sigma_s) + a(eps_tr),
//       a = a_sat (1 - exp(-k2 eps_tr)),  a_sat = (3/2) k1 / k2          (eq. 23b)
//       H_tr = d sigma / d eps_tr = (sigma_f - sigma_s)/eps_m + k2 (a_sat - a)
//       d eps = d sigma / E(n) + d eps_tr, so the tangent is E_t = E(n) H_tr / (E(n) + H_tr)
//   martensite elastic  E_M from n = 1 up to sigma_y (+ b = 0, R = 0)
//   plastic             sigma = sigma_y + R + b,  R = R1 (1 - exp(-m eps_p)),
//       b = b_sat (1 - exp(-k4 eps_p)), b_sat = (3/2) k3 / k4             (eqs. 33, 34b)
//       H_p = m (R1 - R) + k4 (b_sat - b),  E_t = E_M H_p / (E_M + H_p)
// The back stresses saturate near 1 MPa (a_sat = 1 MPa, b_sat = 0.75 MPa with Table 2); they
// are kept. eps(eps_tr) needs int d sigma / E(n): the sigma_f - sigma_s part is closed form,
// the back-stress part is integrated by Simpson's rule on the dense sampling.
//
// Driven: the point model integrated at the scene's nominal strain rate (point layer).
#include <string>
#include <vector>

#include "smawave/material/model.hpp"
#include "smawave/scene/scene.hpp"

namespace smawave::reference {

// A sampled monotone curve sigma(eps) with eps, sigma strictly increasing from (0, 0) (the
// loading direction is handled by the caller: compression is the mirror image).
// stage[i] is the stage of segment [i, i+1].
struct Curve {
  std::vector<double> eps;    // -
  std::vector<double> sigma;  // Pa
  std::vector<Stage> stage;   // size eps.size() - 1
  std::size_t size() const noexcept { return eps.size(); }
  // Linear interpolation; beyond the ends, the end segments are extended linearly.
  double sigma_at(double e) const;
  double eps_at(double s) const;  // inverse of sigma_at (sigma strictly increasing)
  std::size_t segment(double e) const;  // index of the segment containing e (clamped)
  double tangent(std::size_t seg) const;  // slope of segment seg (Pa)
  void append(double e, double s, Stage st);  // adds a vertex; st is the stage of the new segment
};

// Rate-independent backbone of the 1D model at the given thresholds (from
// Model1D::thresholds at the scene's nominal strain rate), sampled densely (samples per
// nonlinear stage) up to stress sigma_cap or strain eps_cap, whichever comes first. The
// plastic branch saturates at sigma_y + R1 + b_sat; beyond the sampled range the curve is
// extended with its last slope. Throws InputError when plasticity would start during the
// transformation (sigma_y <= sigma at n = 1), which this closed form does not cover.
Curve rate_independent_backbone(const MaterialParams& p, const Physics& phys,
                                const Thresholds& th, double sigma_cap, double eps_cap,
                                int samples = 2000);

// Synthetic curves for verification.
Curve elastic_curve(double E, double eps_max);
// E1 up to eps1, then E2 up to eps_max. Stages: austenite_elastic, then s2.
Curve bilinear_curve(double E1, double eps1, double E2, double eps_max,
                     Stage s2 = Stage::transformation);
// Austenite E_A up to sigma_s, transformation E_T up to sigma_f, martensite E_M to eps_max.
Curve trilinear_curve(double E_A, double sigma_s, double E_T, double sigma_f, double E_M,
                      double eps_max);

// Driven backbone: the point model under strain control at |strain_rate| from 0 to eps_max
// (ARKODE DIRK integrator with the scene's point options), `samples` rows, stage per row;
// stops once sigma reaches sigma_cap. Rows where sigma does not increase (overstress
// relaxing) are skipped, so the curve is the running maximum.
Curve driven_backbone(const Model1D& model, const PointIntegratorOptions& opts, double strain_rate,
                      double sigma_cap, double eps_max, int samples = 3000);

// Piecewise-linear approximation with about `segments` segments: every stage boundary and
// kink of `dense` is a vertex; linear stages take one segment; the rest are distributed
// over the nonlinear stages in proportion to their stress span, uniform in stress.
Curve make_polygon(const Curve& dense, int segments);

// Wave speed of a tangent modulus: sqrt(E_t / rho) (0 for E_t <= 0).
double tangent_speed(double E_t, double density);

// The backbone a scene asks for ([solver] backbone = "driven" | "rate_independent"), in the
// loading direction (|sigma|, |eps|), up to the given stress / strain caps. The driven
// backbone is driven to eps = 0.15, and further (doubling, up to eps_cap) until its stress
// reaches sigma_need.
Curve scene_backbone(const Scene& scene, double sigma_cap, double eps_cap, double sigma_need = 0.0);

}  // namespace smawave::reference
