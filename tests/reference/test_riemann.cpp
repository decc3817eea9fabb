// Riemann problems of the p-system on polygons: hulls, wave curves, Rankine-Hugoniot on every
// front, boundary problems, and the three model curves (elastic, bilinear soft / stiff,
// trilinear A/T/M) against hand computations.
#include <boost/test/unit_test.hpp>

#include <cmath>

#include "print_stage.hpp"

#include "smawave/reference/riemann.hpp"

using namespace smawave;
using namespace smawave::reference;
namespace tt = boost::test_tools;

namespace {
constexpr double rho = 6450.0;

// Every front satisfies Rankine-Hugoniot: s [eps] = -[v], s [v] = -[sigma] / rho, and the
// fronts are ordered by speed with matching states.
void check_rh(const Curve& c, const RiemannSolution& sol) {
  for (std::size_t k = 0; k < sol.fronts.size(); ++k) {
    const auto& f = sol.fronts[k];
    const double de = f.right.eps - f.left.eps, dv = f.right.v - f.left.v;
    const double ds = c.sigma_at(f.right.eps) - c.sigma_at(f.left.eps);
    BOOST_TEST(f.speed * de == -dv, tt::tolerance(1e-9));
    BOOST_TEST(f.speed * dv == -ds / rho, tt::tolerance(1e-9));
    if (k > 0) {
      BOOST_TEST(sol.fronts[k - 1].speed <= f.speed);
      BOOST_TEST(sol.fronts[k - 1].right.eps == f.left.eps);
      BOOST_TEST(sol.fronts[k - 1].right.v == f.left.v, tt::tolerance(1e-12));
    }
  }
}
}  // namespace

BOOST_AUTO_TEST_CASE(hull_paths) {
  const Curve soft = bilinear_curve(50e9, 0.01, 5e9, 0.05);
  // Loading on a concave curve follows it (kink kept); unloading bridges it (lower hull).
  const auto up = hull_path(soft, 0.0, 0.03);
  BOOST_TEST(up.size() == 3u);
  BOOST_TEST(up[1] == 0.01);
  const auto down = hull_path(soft, 0.03, 0.0);
  BOOST_TEST(down.size() == 2u);
  const Curve stiff = bilinear_curve(5e9, 0.01, 50e9, 0.05);
  BOOST_TEST(hull_path(stiff, 0.0, 0.03).size() == 2u);
  BOOST_TEST(hull_path(stiff, 0.03, 0.0).size() == 3u);
  // Collinear vertices are merged.
  Curve line;
  for (int k = 0; k <= 10; ++k) line.append(0.001 * k, 50e9 * 0.001 * k, Stage::austenite_elastic);
  BOOST_TEST(hull_path(line, 0.0, 0.01).size() == 2u);
  BOOST_TEST(hull_path(line, 0.004, 0.004).size() == 1u);
}

BOOST_AUTO_TEST_CASE(velocity_integral_is_monotone_and_odd) {
  const Curve c = trilinear_curve(50e9, 380e6, 3e9, 552e6, 10e9, 0.2);
  double prev = -1.0;
  for (int k = 0; k <= 200; ++k) {
    const double e = 0.1 * k / 200.0;
    const double w = velocity_integral(c, rho, 0.0, e);
    BOOST_TEST(w >= prev);
    prev = w;
  }
  BOOST_TEST(velocity_integral(c, rho, 0.0, 0.005) == std::sqrt(50e9 / rho) * 0.005, tt::tolerance(1e-12));
  BOOST_TEST(velocity_integral(c, rho, 0.005, 0.0) == -std::sqrt(50e9 / rho) * 0.005, tt::tolerance(1e-12));
}

BOOST_AUTO_TEST_CASE(linear_elastic_one_wave_and_acoustic_agreement) {
  const Curve c = elastic_curve(53453e6, 0.05);
  const double C = std::sqrt(53453e6 / rho);
  const auto sol = riemann_exact(c, rho, Side::of({0.0, 0.0}), Side::traction(300e6));
  BOOST_TEST_REQUIRE(sol.fronts.size() == 1u);
  BOOST_TEST(sol.fronts[0].speed == -C, tt::tolerance(1e-12));
  BOOST_TEST(sol.fronts[0].stage == Stage::austenite_elastic);
  BOOST_TEST(sol.middle.v == 300e6 / (rho * C), tt::tolerance(1e-12));
  check_rh(c, sol);
  // Same signature: the acoustic solver gives the same answer on a linear curve.
  RiemannSolver solvers[] = {riemann_exact, riemann_acoustic};
  const Side l = Side::of({0.001, 1.0}), r = Side::of({0.003, -2.0});
  const auto a = solvers[0](c, rho, l, r), b = solvers[1](c, rho, l, r);
  BOOST_TEST(a.middle.eps == b.middle.eps, tt::tolerance(1e-9));
  BOOST_TEST(a.middle.v == b.middle.v, tt::tolerance(1e-9));
  BOOST_TEST(a.fronts.size() == b.fronts.size());
  check_rh(c, a);
  // Fixed end: v = 0 doubles the strain of an incident wave.
  const auto w = riemann_exact(c, rho, Side::velocity(0.0), Side::of({0.002, C * 0.002}));
  BOOST_TEST(w.middle.eps == 0.004, tt::tolerance(1e-12));
  BOOST_TEST(w.middle.v == 0.0);
  BOOST_TEST_REQUIRE(w.fronts.size() == 1u);
  BOOST_TEST(w.fronts[0].speed == C, tt::tolerance(1e-12));
  // Velocity at the loaded end.
  const auto vl = riemann_exact(c, rho, Side::of({0.0, 0.0}), Side::velocity(5.0));
  BOOST_TEST(vl.middle.eps == 5.0 / C, tt::tolerance(1e-12));
  BOOST_TEST(vl.sample(-2.0 * C).eps == 0.0);
  BOOST_TEST(vl.sample(-0.5 * C).eps == 5.0 / C, tt::tolerance(1e-12));
}

BOOST_AUTO_TEST_CASE(bilinear_softening_two_waves_at_tangent_speeds) {
  const double E1 = 50e9, E2 = 5e9;
  const Curve c = bilinear_curve(E1, 0.01, E2, 0.1);
  const auto sol = riemann_exact(c, rho, Side::of({0.0, 0.0}), Side::traction(600e6));
  BOOST_TEST_REQUIRE(sol.fronts.size() == 2u);
  BOOST_TEST(sol.fronts[0].speed == -std::sqrt(E1 / rho), tt::tolerance(1e-12));
  BOOST_TEST(sol.fronts[1].speed == -std::sqrt(E2 / rho), tt::tolerance(1e-12));
  BOOST_TEST(sol.fronts[0].follows_curve);
  BOOST_TEST(sol.fronts[1].follows_curve);
  BOOST_TEST(c.sigma_at(sol.fronts[0].right.eps) == 500e6, tt::tolerance(1e-12));
  check_rh(c, sol);
}

BOOST_AUTO_TEST_CASE(bilinear_stiffening_one_shock_at_chord_speed) {
  const double E1 = 5e9, E2 = 50e9;
  const Curve c = bilinear_curve(E1, 0.01, E2, 0.1);
  const double s = 300e6;  // 50 MPa on the first branch, 250 MPa on the second
  const double e = 0.01 + (s - 50e6) / E2;
  const auto sol = riemann_exact(c, rho, Side::of({0.0, 0.0}), Side::traction(s));
  BOOST_TEST_REQUIRE(sol.fronts.size() == 1u);
  BOOST_TEST(sol.fronts[0].speed == -std::sqrt(s / (rho * e)), tt::tolerance(1e-12));
  BOOST_TEST(!sol.fronts[0].follows_curve);
  BOOST_TEST(sol.fronts[0].stage == Stage::mixed);
  check_rh(c, sol);
}

BOOST_AUTO_TEST_CASE(trilinear_precursor_and_composite_at_chord_speed) {
  // E_A 50 GPa to 380 MPa, E_T 3 GPa to 552 MPa, E_M 10 GPa; load 700 MPa.
  const Curve c = trilinear_curve(50e9, 380e6, 3e9, 552e6, 10e9, 0.3);
  const auto sol = riemann_exact(c, rho, Side::of({0.0, 0.0}), Side::traction(700e6));
  // Hand computation: eps_s = 380/50000 = 0.0076, eps_f = eps_s + 172/3000 = 0.0649333,
  // eps = eps_f + 148/10000 = 0.0797333; chord sqrt(320e6 / (6450 * 0.0721333)) = 829.33 m/s.
  const double es = 0.0076, ef = es + 172.0 / 3000.0, e = ef + 148.0 / 10000.0;
  const double chord = std::sqrt((700e6 - 380e6) / (rho * (e - es)));
  BOOST_TEST(chord == 829.33, tt::tolerance(1e-5));  // m/s, by hand
  BOOST_TEST_REQUIRE(sol.fronts.size() == 2u);
  BOOST_TEST(sol.fronts[0].speed == -std::sqrt(50e9 / rho), tt::tolerance(1e-12));
  BOOST_TEST(sol.fronts[0].stage == Stage::austenite_elastic);
  BOOST_TEST(sol.fronts[1].speed == -chord, tt::tolerance(1e-9));
  BOOST_TEST(sol.fronts[1].stage == Stage::mixed);
  BOOST_TEST(!sol.fronts[1].follows_curve);
  BOOST_TEST(sol.middle.eps == e, tt::tolerance(1e-12));
  check_rh(c, sol);
  // Below the martensite line the transformation wave is a contact at the tangent speed.
  const auto t = riemann_exact(c, rho, Side::of({0.0, 0.0}), Side::traction(500e6));
  BOOST_TEST_REQUIRE(t.fronts.size() == 2u);
  BOOST_TEST(t.fronts[1].speed == -std::sqrt(3e9 / rho), tt::tolerance(1e-12));
  BOOST_TEST(t.fronts[1].stage == Stage::transformation);
}

BOOST_AUTO_TEST_CASE(general_riemann_problems_satisfy_rankine_hugoniot) {
  const Curve c = trilinear_curve(50e9, 380e6, 3e9, 552e6, 10e9, 0.3);
  const State states[] = {{0.0, 0.0}, {0.005, 10.0}, {0.03, -5.0}, {0.07, 30.0}, {0.02, 40.0}};
  for (const auto& l : states)
    for (const auto& r : states) {
      const auto sol = riemann_exact(c, rho, Side::of(l), Side::of(r));
      check_rh(c, sol);
      BOOST_TEST(sol.sample(-1e9).eps == l.eps);
      BOOST_TEST(sol.sample(1e9).eps == r.eps);
    }
  // Wall on the left: the middle velocity is 0 and only right-going fronts.
  const auto w = riemann_exact(c, rho, Side::velocity(0.0), Side::of({0.03, 12.0}));
  BOOST_TEST(w.middle.v == 0.0);
  for (const auto& f : w.fronts) BOOST_TEST(f.speed > 0.0);
  check_rh(c, w);
}
