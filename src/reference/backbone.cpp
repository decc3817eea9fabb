// Backbone sigma(eps) for monotone loading and its polygon; see backbone.hpp for the equations.
#include "smawave/reference/backbone.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "smawave/core/error.hpp"
#include "smawave/point/driver.hpp"
#include "smawave/reference/reference.hpp"

namespace smawave::reference {

std::size_t Curve::segment(double e) const {
  if (eps.size() < 2) throw InternalError("Curve::segment: fewer than two vertices");
  const auto it = std::upper_bound(eps.begin(), eps.end(), e);
  const std::ptrdiff_t i = (it - eps.begin()) - 1;
  return static_cast<std::size_t>(std::clamp<std::ptrdiff_t>(i, 0, static_cast<std::ptrdiff_t>(eps.size()) - 2));
}

double Curve::tangent(std::size_t seg) const {
  return (sigma[seg + 1] - sigma[seg]) / (eps[seg + 1] - eps[seg]);
}

double Curve::sigma_at(double e) const {
  const std::size_t i = segment(e);
  return sigma[i] + tangent(i) * (e - eps[i]);
}

double Curve::eps_at(double s) const {
  if (sigma.size() < 2) throw InternalError("Curve::eps_at: fewer than two vertices");
  const auto it = std::upper_bound(sigma.begin(), sigma.end(), s);
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(sigma.size());
  const auto i = static_cast<std::size_t>(std::clamp<std::ptrdiff_t>((it - sigma.begin()) - 1, 0, n - 2));
  return eps[i] + (s - sigma[i]) / tangent(i);
}

void Curve::append(double e, double s, Stage st) {
  if (!eps.empty()) {
    if (!(e > eps.back()) || !(s > sigma.back()))
      throw InputError("", "backbone", std::to_string(s * 1e-6) + " MPa",
                       "the backbone sigma(eps) must increase strictly (hyperbolic p-system)");
    stage.push_back(st);
  }
  eps.push_back(e);
  sigma.push_back(s);
}

double tangent_speed(double E_t, double density) {
  return E_t > 0.0 ? std::sqrt(E_t / density) : 0.0;
}

Curve elastic_curve(double E, double eps_max) {
  Curve c;
  c.append(0.0, 0.0, Stage::austenite_elastic);
  c.append(eps_max, E * eps_max, Stage::austenite_elastic);
  return c;
}

Curve bilinear_curve(double E1, double eps1, double E2, double eps_max, Stage s2) {
  Curve c;
  c.append(0.0, 0.0, Stage::austenite_elastic);
  c.append(eps1, E1 * eps1, Stage::austenite_elastic);
  c.append(eps_max, E1 * eps1 + E2 * (eps_max - eps1), s2);
  return c;
}

Curve trilinear_curve(double E_A, double sigma_s, double E_T, double sigma_f, double E_M,
                      double eps_max) {
  Curve c;
  const double e1 = sigma_s / E_A;
  const double e2 = e1 + (sigma_f - sigma_s) / E_T;
  c.append(0.0, 0.0, Stage::austenite_elastic);
  c.append(e1, sigma_s, Stage::austenite_elastic);
  c.append(e2, sigma_f, Stage::transformation);
  c.append(std::max(eps_max, e2 * 1.5), sigma_f + E_M * (std::max(eps_max, e2 * 1.5) - e2),
           Stage::martensite_elastic);
  return c;
}

namespace {

// Saturating back stress x(s) = x_sat (1 - exp(-k s)), x_sat = (3/2) K / k, and dx/ds.
struct Saturating {
  double K = 0.0, k = 0.0;
  double value(double s) const { return k > 0.0 ? 1.5 * K / k * -std::expm1(-k * s) : 1.5 * K * s; }
  double slope(double s) const { return k > 0.0 ? 1.5 * K * std::exp(-k * s) : 1.5 * K; }
};

// The plastic branch from the last vertex (the yield point), parametrised by eps_p, up to the
// caps on stress and strain.
void append_plastic(Curve& c, const MaterialParams& p, const Thresholds& th, double E_after, int samples,
                    double sigma_cap, double eps_cap) {
  const Saturating bk{p.k3, p.k4};
  const double eps_y = c.eps.back();
  // Sample until the slower of the two saturations (R: rate m, b: rate k4) is complete.
  double rate = 0.0;
  for (double r : {p.m, p.k4})
    if (r > 0.0) rate = rate > 0.0 ? std::min(rate, r) : r;
  const double ep_max = rate > 0.0 ? 14.0 / rate : 0.2;
  for (int i = 1; i <= samples; ++i) {
    // Denser near yield where the tangent changes fastest.
    const double u = static_cast<double>(i) / samples;
    const double ep = ep_max * u * u;
    const double R = p.R1 * -std::expm1(-p.m * ep);
    const double s = th.sigma_y + R + bk.value(ep);
    const double e = eps_y + ep + (s - th.sigma_y) / E_after;
    if (!(s > c.sigma.back()) || !(e > c.eps.back())) break;  // saturated to rounding
    c.append(e, s, Stage::plastic);
    if (c.sigma.back() >= sigma_cap || c.eps.back() >= eps_cap) return;
  }
}

}  // namespace

Curve rate_independent_backbone(const MaterialParams& p, const Physics& phys,
                                const Thresholds& th, double sigma_cap, double eps_cap,
                                int samples) {
  if (samples < 4) samples = 4;
  Curve c;
  c.append(0.0, 0.0, Stage::austenite_elastic);
  const double E_A = p.E_A, E_M = p.E_M;
  auto done = [&] { return c.sigma.back() >= sigma_cap || c.eps.back() >= eps_cap; };
  // Elastic line from the last vertex with modulus E up to stress s_end (or the caps).
  auto elastic_to = [&](double E, double s_end, Stage st) {
    double s = std::min(s_end, sigma_cap);
    double e = c.eps.back() + (s - c.sigma.back()) / E;
    if (e > eps_cap) {
      e = eps_cap;
      s = c.sigma.back() + E * (e - c.eps.back());
    }
    if (s > c.sigma.back()) c.append(e, s, st);
  };
  const bool both_off = !phys.transformation && !phys.plasticity;
  if (both_off) {
    elastic_to(E_A, sigma_cap, Stage::austenite_elastic);
    return c;
  }
  double E_after = E_A;  // elastic modulus once the transformation is over (or skipped)
  Stage elastic_after = Stage::austenite_elastic;
  if (phys.transformation) {
    elastic_to(E_A, th.sigma_s, Stage::austenite_elastic);
    if (done()) return c;
    const Saturating back{p.k1, p.k2};
    const double dS = th.sigma_f - th.sigma_s;
    const double eps0 = c.eps.back();
    auto E_of = [&](double n) { return (1.0 - n) * E_A + n * E_M; };
    // int_0^n dn / E(n), closed form.
    auto inv_int = [&](double n) {
      return std::abs(E_M - E_A) > 1e-9 * E_A ? std::log(E_of(n) / E_A) / (E_M - E_A) : n / E_A;
    };
    double back_int = 0.0;  // int (da/d eps_tr) / E(n) d eps_tr, Simpson per interval
    double prev = 0.0;
    for (int i = 1; i <= samples; ++i) {
      const double etr = p.eps_m * i / samples;
      const double mid = 0.5 * (prev + etr);
      auto f = [&](double x) { return back.slope(x) / E_of(x / p.eps_m); };
      back_int += (etr - prev) / 6.0 * (f(prev) + 4.0 * f(mid) + f(etr));
      prev = etr;
      const double n = etr / p.eps_m;
      const double s = th.sigma_s + n * dS + back.value(etr);
      const double e = eps0 + etr + dS * inv_int(n) + back_int;
      c.append(e, s, Stage::transformation);
      if (done()) return c;
    }
    E_after = E_M;
    elastic_after = Stage::martensite_elastic;
    if (!phys.plasticity) {
      elastic_to(E_M, sigma_cap, Stage::martensite_elastic);
      return c;
    }
    if (th.sigma_y <= c.sigma.back())
      throw InputError("", "solver.backbone", "rate_independent",
                       "plastic yield (" + std::to_string(th.sigma_y * 1e-6) +
                           " MPa) is reached before the end of the transformation (" +
                           std::to_string(c.sigma.back() * 1e-6) +
                           " MPa); the closed-form backbone does not cover that overlap");
  }
  elastic_to(E_after, th.sigma_y, elastic_after);
  if (done()) return c;
  append_plastic(c, p, th, E_after, samples, sigma_cap, eps_cap);
  return c;
}

Curve make_polygon(const Curve& dense, int segments) {
  if (dense.size() < 2) throw InternalError("make_polygon: empty curve");
  // Runs of equal stage.
  struct Run { std::size_t a, b; Stage st; bool linear; double span; };
  std::vector<Run> runs;
  for (std::size_t i = 0; i + 1 < dense.size();) {
    std::size_t j = i;
    while (j + 1 < dense.size() - 1 && dense.stage[j + 1] == dense.stage[i]) ++j;
    Run r{i, j + 1, dense.stage[i], true, dense.sigma[j + 1] - dense.sigma[i]};
    const double slope = (dense.sigma[r.b] - dense.sigma[r.a]) / (dense.eps[r.b] - dense.eps[r.a]);
    for (std::size_t k = r.a + 1; k < r.b; ++k) {
      const double chord = dense.sigma[r.a] + slope * (dense.eps[k] - dense.eps[r.a]);
      if (std::abs(dense.sigma[k] - chord) > 1e-9 * std::abs(r.span)) r.linear = false;
    }
    runs.push_back(r);
    i = j + 1;
  }
  double nonlinear_span = 0.0;
  int linear_runs = 0;
  for (const auto& r : runs) {
    if (r.linear) ++linear_runs; else nonlinear_span += r.span;
  }
  const int budget = std::max(segments - linear_runs, 1);
  Curve poly;
  poly.eps.push_back(dense.eps.front());
  poly.sigma.push_back(dense.sigma.front());
  for (const auto& r : runs) {
    int nseg = 1;
    if (!r.linear && nonlinear_span > 0.0)
      nseg = std::max(1, static_cast<int>(std::lround(budget * r.span / nonlinear_span)));
    nseg = std::min<int>(nseg, static_cast<int>(r.b - r.a));
    for (int k = 1; k <= nseg; ++k) {
      double e, s;
      if (k == nseg) {
        e = dense.eps[r.b];
        s = dense.sigma[r.b];
      } else {
        s = dense.sigma[r.a] + r.span * k / nseg;
        // Inverse interpolation restricted to the run.
        const auto first = dense.sigma.begin() + static_cast<std::ptrdiff_t>(r.a);
        const auto last = dense.sigma.begin() + static_cast<std::ptrdiff_t>(r.b) + 1;
        const auto it = std::upper_bound(first, last, s);
        const std::size_t i = static_cast<std::size_t>(std::max<std::ptrdiff_t>((it - dense.sigma.begin()) - 1, static_cast<std::ptrdiff_t>(r.a)));
        const std::size_t ii = std::min(i, r.b - 1);
        e = dense.eps[ii] + (s - dense.sigma[ii]) / dense.tangent(ii);
      }
      if (e > poly.eps.back() && s > poly.sigma.back()) poly.append(e, s, r.st);
    }
  }
  return poly;
}

}  // namespace smawave::reference

namespace smawave::reference {

Curve driven_backbone(const Model1D& model, const PointIntegratorOptions& opts, double strain_rate,
                      double sigma_cap, double eps_max, int samples) {
  auto integ = make_point_integrator("arkode-dirk", model, opts);
  PointPath path;
  path.control = PathControl::strain;
  path.strain_rate = std::abs(strain_rate);
  path.strain_max = eps_max;
  path.samples = samples;
  const auto rows = drive_point(model, *integ, path, 0.0);
  Curve c;
  c.append(0.0, 0.0, Stage::austenite_elastic);
  for (const auto& r : rows) {
    // Keep the curve strictly increasing: where the overstress relaxes and sigma dips, the
    // running maximum is kept (the row is skipped).
    if (!(r.strain > c.eps.back()) || !(r.stress > c.sigma.back())) continue;
    c.append(r.strain, r.stress, r.stage);
    if (r.stress >= sigma_cap) break;
  }
  if (c.size() < 2)
    throw SolverError("arkode-dirk", "driven_backbone", 0, "EMPTY_BACKBONE", 0.0,
                      "the driven point model gave no increasing stress");
  return c;
}

namespace {

Curve make_rate_independent(const Scene& scene, double sigma_cap, double eps_cap, double /*sigma_need*/) {
  const Model1D model(scene.material, scene.physics);
  const Thresholds th = model.thresholds(std::abs(scene.material.nominal_strain_rate));
  return rate_independent_backbone(scene.material, scene.physics, th, sigma_cap, eps_cap);
}

Curve make_driven(const Scene& scene, double sigma_cap, double eps_cap, double sigma_need) {
  const Model1D model(scene.material, scene.physics);
  // Drive to eps = 0.15 first; if that stays below the stress the scene needs, go further.
  double eps_max = std::min(eps_cap, 0.15);
  for (;;) {
    Curve c = driven_backbone(model, scene.solver.point, scene.material.nominal_strain_rate, sigma_cap, eps_max,
                              static_cast<int>(20000 * eps_max));
    if (c.sigma.back() >= sigma_need || eps_max >= eps_cap) return c;
    eps_max = std::min(2.0 * eps_max, eps_cap);
  }
}

// The backbones: {id, name, make}.
constexpr BackboneEntry kBackbones[] = {{Backbone::driven, "driven", make_driven},
                                        {Backbone::rate_independent, "rate_independent", make_rate_independent}};

}  // namespace

Curve scene_backbone(const Scene& scene, double sigma_cap, double eps_cap, double sigma_need) {
  return entry_of(backbones(), scene.solver.backbone).make(scene, sigma_cap, eps_cap, sigma_need);
}

}  // namespace smawave::reference

namespace smawave {
std::span<const BackboneEntry> backbones() { return reference::kBackbones; }
}  // namespace smawave
