// Backbone curves and their polygon: closed-form rate-independent backbone of the 1D model
// (tangents, saturation, stage order), synthetic curves, polygon vertices at the kinks.
#define BOOST_TEST_MODULE reference_unit
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <utility>

#include "print_stage.hpp"

#include "smawave/core/error.hpp"
#include "smawave/material/params.hpp"
#include "smawave/reference/backbone.hpp"

using namespace smawave;
using namespace smawave::reference;

namespace {
Thresholds table2_thresholds() { return {380e6, 552e6, 730e6}; }
}  // namespace

BOOST_AUTO_TEST_CASE(curve_interpolation_and_inverse) {
  const Curve c = bilinear_curve(50e9, 0.01, 5e9, 0.05);
  BOOST_TEST(c.sigma_at(0.005) == 250e6, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(c.sigma_at(0.02) == 550e6, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(c.eps_at(550e6) == 0.02, boost::test_tools::tolerance(1e-12));
  // Extension beyond the ends with the end slopes.
  BOOST_TEST(c.sigma_at(0.06) == 750e6, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(c.sigma_at(-0.001) == -50e6, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(c.tangent(c.segment(0.03)) == 5e9, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(tangent_speed(53453e6, 6450.0) == 2878.76, boost::test_tools::tolerance(1e-4));
  BOOST_TEST(tangent_speed(-1.0, 6450.0) == 0.0);
  Curve bad;
  bad.append(0.0, 0.0, Stage::austenite_elastic);
  BOOST_REQUIRE_THROW(bad.append(0.01, -1.0, Stage::austenite_elastic), InputError);
}

BOOST_AUTO_TEST_CASE(rate_independent_backbone_stages_and_tangents) {
  const MaterialParams p = preset("niti-tension");
  const Physics phys;
  const Thresholds th = table2_thresholds();
  const Curve c = rate_independent_backbone(p, phys, th, 2e9, 0.5, 2000);
  // Austenite elastic up to sigma_s with E_A.
  BOOST_TEST(c.stage.front() == Stage::austenite_elastic);
  BOOST_TEST(c.sigma[1] == 380e6, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(c.tangent(0) == p.E_A, boost::test_tools::tolerance(1e-12));
  // Transformation: first tangent E_A H / (E_A + H), H = (sf - ss)/eps_m + k2 a_sat.
  const double H0 = (552e6 - 380e6) / p.eps_m + 1.5 * p.k1;
  const double Et0 = p.E_A * H0 / (p.E_A + H0);
  BOOST_TEST(c.stage[1] == Stage::transformation);
  BOOST_TEST(c.tangent(1) == Et0, boost::test_tools::tolerance(2e-3));
  // End of transformation: sigma_f + a_sat (1 - exp(-k2 eps_m)); transformation strain eps_m.
  std::size_t last_tr = 0;
  for (std::size_t k = 0; k < c.stage.size(); ++k)
    if (c.stage[k] == Stage::transformation) last_tr = k;
  const double a_sat = 1.5 * p.k1 / p.k2;
  BOOST_TEST(c.sigma[last_tr + 1] == 552e6 + a_sat * -std::expm1(-p.k2 * p.eps_m),
             boost::test_tools::tolerance(1e-12));
  // Strain at the end of transformation: sigma_s/E_A + eps_m + int dsigma / E(n) (closed form
  // for the sigma_f - sigma_s part, back-stress part bounded by a_sat / E_M).
  const double e_end = 380e6 / p.E_A + p.eps_m + (552e6 - 380e6) * std::log(p.E_M / p.E_A) / (p.E_M - p.E_A);
  BOOST_TEST(c.eps[last_tr + 1] > e_end);
  BOOST_TEST(c.eps[last_tr + 1] < e_end + a_sat / p.E_M);
  // Martensite elastic E_M up to sigma_y.
  BOOST_TEST(c.stage[last_tr + 1] == Stage::martensite_elastic);
  BOOST_TEST(c.tangent(last_tr + 1) == p.E_M, boost::test_tools::tolerance(1e-9));
  BOOST_TEST(c.sigma[last_tr + 2] == 730e6, boost::test_tools::tolerance(1e-12));
  // Plastic: first tangent E_M H_p / (E_M + H_p), H_p = m R1 + k4 b_sat; saturation.
  const double Hp = p.m * p.R1 + 1.5 * p.k3;
  BOOST_TEST(c.stage[last_tr + 2] == Stage::plastic);
  BOOST_TEST(c.tangent(last_tr + 2) == p.E_M * Hp / (p.E_M + Hp), boost::test_tools::tolerance(2e-3));
  const double sat = 730e6 + p.R1 + 1.5 * p.k3 / p.k4;
  BOOST_TEST(c.sigma.back() < sat);
  BOOST_TEST(c.sigma.back() > sat - 1e-3 * sat);
  // Concave transformation branch (hypoelastic: E(n) falls with n): tangents decrease.
  for (std::size_t k = 2; k <= last_tr; ++k) BOOST_TEST(c.tangent(k) <= c.tangent(k - 1) * (1 + 1e-9));
}

BOOST_AUTO_TEST_CASE(rate_independent_backbone_caps_and_physics_switches) {
  const MaterialParams p = preset("niti-tension");
  const Thresholds th = table2_thresholds();
  const Curve capped = rate_independent_backbone(p, Physics{}, th, 450e6, 0.5, 500);
  BOOST_TEST(capped.sigma.back() >= 450e6);
  BOOST_TEST(capped.sigma[capped.size() - 2] < 450e6);
  Physics el;
  el.transformation = el.plasticity = false;
  const Curve e = rate_independent_backbone(p, el, th, 1e9, 0.5, 500);
  BOOST_TEST(e.size() == 2u);
  BOOST_TEST(e.sigma.back() == 1e9, boost::test_tools::tolerance(1e-12));
  Physics noplast;
  noplast.plasticity = false;
  const Curve m = rate_independent_backbone(p, noplast, th, 1.5e9, 0.5, 500);
  BOOST_TEST(m.stage.back() == Stage::martensite_elastic);
  // Yield before the end of the transformation is outside the closed form.
  BOOST_REQUIRE_THROW(rate_independent_backbone(p, Physics{}, {380e6, 552e6, 500e6}, 1e9, 0.5, 100),
                      InputError);
}

BOOST_AUTO_TEST_CASE(polygon_keeps_kinks_and_converges) {
  const MaterialParams p = preset("niti-tension");
  const Curve dense = rate_independent_backbone(p, Physics{}, table2_thresholds(), 2e9, 0.5, 2000);
  double prev_err = 0.0;
  for (int n : {25, 50, 100, 200}) {
    const Curve poly = make_polygon(dense, n);
    BOOST_TEST(static_cast<int>(poly.size()) - 1 <= n + 3);
    // Stage boundaries of the dense curve are vertices of the polygon.
    for (std::size_t k = 1; k < dense.stage.size(); ++k)
      if (dense.stage[k] != dense.stage[k - 1]) {
        bool found = false;
        for (double e : poly.eps) found = found || std::abs(e - dense.eps[k]) < 1e-15;
        BOOST_TEST(found);
      }
    // Linear stages have one segment.
    BOOST_TEST(poly.stage[0] == Stage::austenite_elastic);
    BOOST_TEST(poly.stage[1] == Stage::transformation);
    // Interpolation error (max over the dense vertices) falls at least like h: vertices are
    // uniform in stress, and near the plastic saturation one edge spans a long strain range.
    double err = 0.0;
    for (std::size_t k = 0; k < dense.size(); ++k)
      err = std::max(err, std::abs(poly.sigma_at(dense.eps[k]) - dense.sigma[k]));
    if (prev_err > 0.0) BOOST_TEST(prev_err / err > 1.8);
    prev_err = err;
  }
}

BOOST_AUTO_TEST_CASE(driven_backbone_tends_to_the_rate_independent_one) {
  // The driven backbone integrates H1's point model (arkode-dirk). With a fast overstress law
  // (rate_ref = 1e6 1/s: overstress ~ Z (rate / rate_ref)^(1/3) ~ 1 MPa in transformation) it
  // must approach the closed-form rate-independent curve; with the default law it lies above.
  MaterialParams p = preset("niti-tension");
  Physics phys;
  phys.rate_dependence = false;
  const Thresholds th = table2_thresholds();
  const Curve ri = rate_independent_backbone(p, phys, th, 2e9, 0.5, 2000);
  const Curve dflt = driven_backbone(Model1D(p, phys), PointIntegratorOptions{}, 1000.0, 2e9, 0.1, 1000);
  BOOST_TEST(dflt.tangent(0) == p.E_A, boost::test_tools::tolerance(1e-6));
  BOOST_TEST(dflt.stage.front() == Stage::austenite_elastic);
  for (std::size_t k = 1; k < dflt.size(); ++k) BOOST_TEST(dflt.sigma[k] > dflt.sigma[k - 1]);
  bool seen_tr = false, seen_m = false, seen_p = false;
  for (auto s : dflt.stage) {
    seen_tr = seen_tr || s == Stage::transformation;
    seen_m = seen_m || s == Stage::martensite_elastic;
    seen_p = seen_p || s == Stage::plastic;
  }
  BOOST_TEST(seen_tr);
  BOOST_TEST(seen_m);
  BOOST_TEST(seen_p);
  for (double e : {0.02, 0.04, 0.07, 0.09}) BOOST_TEST(dflt.sigma_at(e) > ri.sigma_at(e) - 1e6);
  p.rate_ref = 1e6;
  const Curve fast = driven_backbone(Model1D(p, phys), PointIntegratorOptions{}, 1000.0, 2e9, 0.1, 1000);
  // Bounds: transformation / martensite within 3 MPa (overstress <= Z1 (1e-3)^(1/3) = 1 MPa);
  // plastic within Z2 (1e-3)^(1/3) = 17 MPa.
  const std::pair<double, double> checks[] = {{0.005, 3e6}, {0.02, 3e6}, {0.04, 3e6}, {0.07, 3e6}, {0.09, 17e6}};
  for (auto [e, tol] : checks)
    BOOST_TEST(std::abs(fast.sigma_at(e) - ri.sigma_at(e)) < tol, "eps " << e << ": driven "
               << fast.sigma_at(e) * 1e-6 << " MPa, rate-independent " << ri.sigma_at(e) * 1e-6);
}
