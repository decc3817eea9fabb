// MOL rod on an elastic (non-NiTi) rod: front speed, reflection doubling, the layout of the ODE
// system, the order of convergence of both schemes, and no overshoot at a shock.
#define BOOST_TEST_MODULE mol_elastic
#include <boost/test/data/test_case.hpp>
#include <boost/test/unit_test.hpp>

#include <cmath>

#include "mol_test_util.hpp"
#include "smawave/core/error.hpp"
#include "smawave/rod/mol.hpp"
#include "smawave/rod/registry.hpp"

using namespace smawave;
using namespace smawave::moltest;
namespace bdata = boost::unit_test::data;

// Every MOL integrator of the registry (split is ssp on an elastic rod: nothing relaxes).
BOOST_DATA_TEST_CASE(front_speed_and_reflection, bdata::make(mol_integrator_names()), integ) {
  Scene s = elastic_scene(400, integ);
  const double c = kC(), S = 100e6;
  const double t1 = 0.2 / c, t2 = 0.8 / c, t3 = 1.5 / c;
  s.output.profile_times = {t1, t2, t3};
  const RodResult r = run_mol(s);
  BOOST_TEST_REQUIRE(r.profiles.size() == 3u);
  const double x1 = crossing(r.profiles[0], 0.5 * S), x2 = crossing(r.profiles[1], 0.5 * S);
  const double speed = (x1 - x2) / (t2 - t1);
  BOOST_TEST_MESSAGE(integ << ": front speed " << speed << " m/s (sqrt(E/rho) = " << c
                           << "), steps " << r.stats.at("steps"));
  BOOST_TEST(std::abs(speed / c - 1.0) < 0.005);
  // After the reflection at the fixed end the stress there doubles.
  const Profile& p = r.profiles[2];
  double lo = INFINITY, hi = -INFINITY;
  for (std::size_t i = 0; i < p.x.size(); ++i)
    if (p.x[i] > 0.02 && p.x[i] < 0.4) { lo = std::min(lo, p.stress[i]); hi = std::max(hi, p.stress[i]); }
  BOOST_TEST_MESSAGE(integ << ": reflected stress in [" << lo << ", " << hi << "] Pa");
  BOOST_TEST(std::abs(lo / (2 * S) - 1.0) < 0.01);
  BOOST_TEST(std::abs(hi / (2 * S) - 1.0) < 0.01);
  BOOST_TEST(r.method.rfind(std::string(integ) + "/muscl-superbee", 0) == 0u);
  BOOST_TEST(r.stats.at("steps") > 0.0);
}

BOOST_AUTO_TEST_CASE(elastic_scene_has_no_constitutive_unknowns) {
  Scene s = elastic_scene(200, "imex");
  s.output.end_time = 0.5 / kC();
  const RodResult r = run_mol(s);
  BOOST_TEST(r.stats.at("unknowns_per_cell") == 2.0);
  BOOST_TEST(r.stats.at("unknowns") == 2.0 * 200 + 1);
  // Energy: W = K + U up to the scheme's numerical dissipation at the front.
  const EnergyRecord& e = r.energy.back();
  BOOST_TEST(e.external_work > 0.0);
  // The Godunov/MUSCL flux only dissipates: W >= K + U, by a few percent after 100 cells.
  BOOST_TEST_MESSAGE("elastic energy balance error " << e.balance_error);
  BOOST_TEST(e.balance_error >= 0.0);
  BOOST_TEST(e.balance_error < 0.03);
}

// Unknown integrator, scheme and limiter names are refused at load: see tests/io/test_case.cpp,
// rod_solver_options_are_checked_at_load.

// A smooth pulse sigma(x, t) = g(t - (L - x)/c), g = S sin^2(pi t / tau) for t < tau, travelling
// from the loaded end; L1 error of the cell values against exact cell averages at t = 0.6 L/c.
namespace {
double pulse_error(const std::string& scheme, int cells) {
  const double c = kC(), S = 100e6, tau = 0.4 / c, PI = std::acos(-1.0);
  Scene s = elastic_scene(cells, "erk", S);
  std::vector<double> tt, vv;
  const int M = 4000;
  for (int k = 0; k <= M; ++k) {
    const double t = tau * k / M;
    tt.push_back(t);
    vv.push_back(S * std::pow(std::sin(PI * t / tau), 2));
  }
  s.loading.history = History(tt, vv, true);
  s.solver.mol_scheme = parse_name<MolScheme>(scheme);
  s.solver.rtol = 1e-9;
  const double tend = 0.6 / c;
  s.output.end_time = tend;
  s.output.profile_times = {tend};
  const RodResult r = run_mol(s);
  const Profile& p = r.profiles.at(0);
  const double dx = 1.0 / cells;
  const double gx[3] = {-std::sqrt(0.6), 0.0, std::sqrt(0.6)}, gw[3] = {5.0 / 9, 8.0 / 9, 5.0 / 9};
  double err = 0.0;
  for (int i = 0; i < cells; ++i) {
    double avg = 0.0;
    for (int q = 0; q < 3; ++q) {
      const double x = p.x[i] + 0.5 * dx * gx[q];
      avg += 0.5 * gw[q] * s.loading.history.value(tend - (1.0 - x) / c);
    }
    err += std::abs(p.stress[i] - avg) * dx;
  }
  return err / (S * c * tau);  // relative to the pulse's L1 size scale
}
}  // namespace

BOOST_AUTO_TEST_CASE(observed_order_of_convergence) {
  double eg[3], em[3];
  const int n[3] = {200, 400, 800};
  for (int k = 0; k < 3; ++k) {
    eg[k] = pulse_error("godunov", n[k]);
    em[k] = pulse_error("muscl", n[k]);
  }
  const double pg = std::log2(eg[1] / eg[2]), pm = std::log2(em[1] / em[2]);
  BOOST_TEST_MESSAGE("godunov L1 errors " << eg[0] << " " << eg[1] << " " << eg[2] << " order " << pg);
  BOOST_TEST_MESSAGE("muscl   L1 errors " << em[0] << " " << em[1] << " " << em[2] << " order " << pm);
  BOOST_TEST(pg > 0.8);
  BOOST_TEST(pg < 1.2);
  BOOST_TEST(pm > 1.7);
  BOOST_TEST(pm < 2.4);
  BOOST_TEST(em[2] < eg[2] / 5);
}

BOOST_DATA_TEST_CASE(no_overshoot_at_a_shock, bdata::make({"mc", "minmod", "vanleer", "superbee", "hybrid"}), lim) {
  Scene s = elastic_scene(400, "erk");
  const double c = kC(), S = 100e6;
  s.solver.mol_limiter = parse_name<MolLimiter>(lim);
  s.output.end_time = 0.9 / c;
  s.output.profile_times = {0.3 / c, 0.6 / c, 0.9 / c};
  const RodResult r = run_mol(s);
  for (const Profile& p : r.profiles) {
    const double hi = max_of(p.stress), lo = min_of(p.stress);
    BOOST_TEST_MESSAGE(lim << " t = " << p.t << ": stress in [" << lo / S << ", " << hi / S << "] S");
    BOOST_TEST(hi <= 1.02 * S);
    BOOST_TEST(lo >= -0.02 * S);
  }
}
