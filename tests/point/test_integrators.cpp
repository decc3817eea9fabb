// Point integrators: registry, elastic skip, agreement on the paper's paths (Figs. 8 and 16),
// measured order of the fixed-step methods, rate-independent limit, consistent tangent,
// failure reporting.
#define BOOST_TEST_MODULE point
#include <boost/test/data/test_case.hpp>
#include <boost/test/unit_test.hpp>

#include <cmath>

#include "smawave/core/error.hpp"
#include "smawave/core/registry.hpp"
#include "smawave/point/driver.hpp"
#include "print.hpp"

using namespace smawave;
namespace bdata = boost::unit_test::data;

namespace {
// The documented names (README, docs/model.md), pinned once; every other test iterates the registry.
const std::vector<std::string> kDocumentedNames = {"arkode-dirk", "arkode-erk", "cvode-bdf",
                                                   "semi-implicit", "return-map"};
const std::vector<std::string>& kNames = point_integrator_names();

bool fixed_method(const std::string& n) { return point_integrator_entry(parse_name<PointMethod>(n)).traits.fixed_step; }
// The integrators on SUNDIALS (ARKODE, CVODE).
std::vector<std::string> sundials_names() {
  return names_where(point_integrators(), [](const auto& e) { return e.traits.package != SundialsPackage::none; });
}

// "Tight": SUNDIALS rtol 1e-12 (atol scaled alike); backward Euler with 1e-7 strain per call.
PointIntegratorOptions tight() {
  PointIntegratorOptions o;
  o.rtol = 1e-12;
  for (auto& a : o.atol) a *= 1e-6;
  return o;
}

std::vector<PointRow> run_path(const std::string& name, const Model1D& m, double rate,
                               double strain_max, int samples) {
  auto it = make_point_integrator(name, m, tight());
  PointPath p;
  p.strain_rate = rate;
  p.strain_max = strain_max;
  p.samples = samples;
  p.max_strain_increment = fixed_method(name) ? 1e-7 : 1e-4;
  return drive_point(m, *it, p, 6450.0);
}

double max_rel_diff(const std::vector<PointRow>& a, const std::vector<PointRow>& b) {
  BOOST_REQUIRE_EQUAL(a.size(), b.size());
  double d = 0.0, peak = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    d = std::max(d, std::abs(a[i].stress - b[i].stress));
    peak = std::max(peak, std::abs(b[i].stress));
  }
  return d / peak;
}
}  // namespace

BOOST_AUTO_TEST_CASE(registry_names_and_errors) {
  BOOST_TEST(point_integrator_names() == kDocumentedNames, boost::test_tools::per_element());
  const Model1D m(preset("niti-tension"), Physics{});
  // Each entry makes the integrator it names; by id and by name alike.
  for (const auto& e : point_integrators()) {
    BOOST_TEST(make_point_integrator(e.id, m, PointIntegratorOptions{})->name() == e.name);
    BOOST_TEST(make_point_integrator(e.name, m, PointIntegratorOptions{})->name() == e.name);
    BOOST_TEST(name_of(e.id) == std::string(e.name));
  }
  try {
    make_point_integrator("cvode-bfd", m, PointIntegratorOptions{});
    BOOST_FAIL("no throw");
  } catch (const InputError& e) {
    BOOST_TEST(e.key() == "solver.point_integrator");
    BOOST_TEST(std::string(e.what()).find("did you mean 'cvode-bdf'") != std::string::npos);
  }
}

BOOST_DATA_TEST_CASE(elastic_path_is_exact_and_skips_the_solver, bdata::make(kNames), name) {
  const auto p = preset("niti-tension");
  for (const Physics ph : {Physics{}, Physics{false, false, true}}) {
    const Model1D m(p, ph);
    auto it = make_point_integrator(name, m, PointIntegratorOptions{});
    State1D y;
    PointHint h;
    const double rate = 1000.0, dt = 1e-7;
    const int n = ph.elastic() ? 1000 : 60;  // 0.006 < sigma_s / E_A; elastic physics: 0.1
    for (int k = 0; k < n; ++k) it->advance(y, rate, dt, &h);
    BOOST_TEST(y.stress == p.E_A * rate * dt * n, boost::test_tools::tolerance(1e-12));
    BOOST_TEST(y.eps_tr == 0.0);
    BOOST_TEST(y.eps_p == 0.0);
    BOOST_TEST(it->stats().calls == n);
    BOOST_TEST(it->stats().elastic_skips == n);
    BOOST_TEST(it->stats().steps == 0);
    BOOST_TEST(it->stats().rhs_evals == 0);
    BOOST_TEST(it->tangent() == p.E_A);
  }
}

// Fig. 8: tension, 1000 1/s to strain 0.12, with the default (rate-dependent) thresholds and
// with rate-independent ones (which pass n = 1 and the martensite elastic stage).
BOOST_DATA_TEST_CASE(agree_on_fig8_path, bdata::make(kNames), name) {
  if (name == "arkode-dirk") return;  // the reference
  for (bool rd : {true, false}) {
    auto p = preset("niti-tension");
    p.nominal_strain_rate = 1000.0;
    const Model1D m(p, Physics{true, true, rd});
    const auto ref = run_path("arkode-dirk", m, 1000.0, 0.12, 121);
    const auto got = run_path(name, m, 1000.0, 0.12, 121);
    BOOST_TEST_CONTEXT("rate_dependence=" << rd) {
      BOOST_TEST(max_rel_diff(got, ref) <= 1e-6);
      BOOST_TEST(got.back().eps_p > 0.0);  // the path reaches plasticity
    }
  }
}

// Fig. 16: compression preset, nominal strain rates 500 .. 3000 1/s, to strain -0.12.
BOOST_DATA_TEST_CASE(agree_on_fig16_paths, bdata::make(kNames), name) {
  if (name == "arkode-dirk") return;
  for (double rate : {500.0, 1500.0, 2100.0, 3000.0}) {
    auto p = preset("niti-compression");
    p.nominal_strain_rate = rate;
    const Model1D m(p, Physics{});
    const auto ref = run_path("arkode-dirk", m, rate, -0.12, 61);
    const auto got = run_path(name, m, rate, -0.12, 61);
    BOOST_TEST_CONTEXT("rate " << rate) {
      BOOST_TEST(max_rel_diff(got, ref) <= 1e-6);
      BOOST_TEST(got.back().n == 1.0);
      BOOST_TEST(got.back().stress < -1.0e9);
    }
  }
}

// Fixed-step convergence on a smooth stretch of transformation (no switch inside): the error
// at t = 2 us against a tight reference must fall as h^p.
struct OrderCase {
  std::string integrator, table;
  double order;
  int N0;  // coarsest number of steps over 2 us (stability / fixed-point contraction)
};
std::ostream& operator<<(std::ostream& os, const OrderCase& c) {
  return os << c.integrator << "/" << (c.table.empty() ? "-" : c.table);
}

BOOST_DATA_TEST_CASE(fixed_step_order,
                     bdata::make({OrderCase{"return-map", "", 1.0, 16},
                                  OrderCase{"semi-implicit", "", 1.0, 64},
                                  OrderCase{"arkode-dirk", "ARKODE_SDIRK_2_1_2", 2.0, 8},
                                  OrderCase{"arkode-dirk", "ARKODE_ARK324L2SA_DIRK_4_2_3", 3.0, 4},
                                  OrderCase{"arkode-erk", "ARKODE_HEUN_EULER_2_1_2", 2.0, 32},
                                  OrderCase{"arkode-erk", "ARKODE_BOGACKI_SHAMPINE_4_2_3", 3.0, 32},
                                  OrderCase{"arkode-erk", "ARKODE_ZONNEVELD_5_3_4", 4.0, 32}}),
                     c) {
  const Model1D m(preset("niti-tension"), Physics{true, true, false});
  const double rate = 1000.0, T = 2e-6;
  // start inside the transformation (strain 0.02)
  State1D y0;
  {
    auto it = make_point_integrator("arkode-dirk", m, tight());
    PointHint h;
    for (int k = 0; k < 200; ++k) it->advance(y0, rate, 1e-7, &h);
  }
  BOOST_REQUIRE(m.stage(y0, rate) == Stage::transformation);
  // reference: Verner 6(5) with 2048 fixed steps (error far below the coarse runs')
  State1D ref = y0;
  {
    auto o = tight();
    o.fixed_step = T / 2048;
    o.butcher_table = "ARKODE_VERNER_8_5_6";
    o.rootfinding = false;
    auto it = make_point_integrator("arkode-erk", m, o);
    it->advance(ref, rate, T);
  }
  std::vector<double> err;
  for (int N : {c.N0, 2 * c.N0, 4 * c.N0}) {
    auto o = tight();  // tight rtol: ARKODE's Newton converges fully inside each fixed step
    o.fixed_step = T / N;
    o.butcher_table = c.table;
    o.rootfinding = false;
    o.iter_tol = 1e-13;
    o.max_iters = 200;
    auto it = make_point_integrator(c.integrator, m, o);
    State1D y = y0;
    it->advance(y, rate, T);
    BOOST_TEST(it->stats().not_converged == 0);
    err.push_back(std::abs(y.stress - ref.stress) / std::abs(ref.stress));
  }
  const double p1 = std::log2(err[0] / err[1]), p2 = std::log2(err[1] / err[2]);
  BOOST_TEST_MESSAGE(c << ": errors " << err[0] << " " << err[1] << " " << err[2]
                       << ", orders " << p1 << " " << p2);
  BOOST_TEST(std::abs(p2 - c.order) <= 0.25);
  BOOST_TEST(std::abs(p1 - c.order) <= 0.4);
}

// Z1, Z2 -> 0: the overstress vanishes and the stress follows the rate-independent
// thresholds sigma_s(n) + a (transformation) and sigma_y + R + b (plasticity) at any rate.
BOOST_DATA_TEST_CASE(small_Z_gives_rate_independent_thresholds,
                     bdata::make({"return-map", "cvode-bdf", "arkode-dirk"}), name) {
  auto p = preset("niti-tension");
  p.Z1 = 1e5;  // 0.1 MPa
  p.Z2 = 1e5;
  const Model1D m(p, Physics{true, true, false});
  const Thresholds th = m.thresholds(1.0);
  for (double rate : {100.0, 3000.0}) {
    auto it = make_point_integrator(name, m, PointIntegratorOptions{});
    State1D y;
    PointHint h;
    const double dt = 1e-5 / rate;  // 1e-5 strain per call
    double tr_dev = 0.0, pl_dev = 0.0;
    for (int k = 0; k < 12000; ++k) {  // to strain 0.12
      it->advance(y, rate, dt, &h);
      const double nn = m.n(y);
      if (nn > 0.05 && nn < 0.95)
        tr_dev = std::max(tr_dev, std::abs(y.stress - y.a - ((1 - nn) * th.sigma_s + nn * th.sigma_f)));
      if (y.eps_p > 1e-4) pl_dev = std::max(pl_dev, std::abs(y.stress - y.b - th.sigma_y - y.R));
    }
    BOOST_TEST_CONTEXT(name << " rate " << rate) {
      BOOST_TEST(tr_dev <= 0.5e6);  // Pa; with Z1 = 10 MPa it would be about 14 MPa at 3000 1/s
      BOOST_TEST(pl_dev <= 0.5e6);
      BOOST_TEST(y.eps_p > 1e-3);
    }
  }
}

// dt = 0.1 us in the transforming state: the paper's fixed point does not contract
// (h dlambda/dF E > 1), so the step is halved; the result is backward Euler at the halved step.
BOOST_AUTO_TEST_CASE(semi_implicit_halves_when_the_fixed_point_diverges) {
  const Model1D m(preset("niti-tension"), Physics{true, true, false});
  State1D y0;
  {
    auto it = make_point_integrator("return-map", m, PointIntegratorOptions{});
    for (int k = 0; k < 200; ++k) it->advance(y0, 1000.0, 1e-7);
  }
  BOOST_REQUIRE(m.stage(y0, 1000.0) == Stage::transformation);
  PointIntegratorOptions o;
  o.iter_tol = 1e-13;
  o.max_iters = 400;
  auto si = make_point_integrator("semi-implicit", m, o);
  State1D a = y0;
  si->advance(a, 1000.0, 1e-7);
  BOOST_TEST(si->stats().not_converged >= 1);
  BOOST_TEST_MESSAGE("semi-implicit: steps " << si->stats().steps << " not_converged " << si->stats().not_converged << " iters " << si->stats().nonlin_iters);
  // The substeps are halvings of 0.1 us; backward Euler with uniform steps of the finest and
  // coarsest accepted sizes brackets the result (the BE error is monotone in h here).
  const int levels = static_cast<int>(si->stats().not_converged);
  std::vector<double> bracket;
  for (int l : {1, levels}) {
    o.fixed_step = 1e-7 / std::pow(2.0, l);
    auto rm = make_point_integrator("return-map", m, o);
    State1D b = y0;
    rm->advance(b, 1000.0, 1e-7);
    bracket.push_back(b.stress);
  }
  const double lo = std::min(bracket[0], bracket[1]), hi = std::max(bracket[0], bracket[1]);
  BOOST_TEST(a.stress >= lo - 1e-9 * std::abs(lo));
  BOOST_TEST(a.stress <= hi + 1e-9 * std::abs(hi));
  BOOST_TEST(hi - lo <= 1e-5 * std::abs(hi));
}

BOOST_AUTO_TEST_CASE(return_map_tangent_is_consistent) {
  const Model1D m(preset("niti-tension"), Physics{true, true, false});
  auto it = make_point_integrator("return-map", m, PointIntegratorOptions{});
  for (double strain : {0.02, 0.1}) {  // transforming, plastic
    State1D y0;
    PointHint h;
    const double rate = 1000.0, dt = 1e-7;
    for (int k = 0; k < static_cast<int>(strain / (rate * dt)); ++k) it->advance(y0, rate, dt, &h);
    State1D y = y0;
    it->advance(y, rate, dt);
    const double Et = it->tangent();
    const double d = 1e-4 * rate;
    State1D yp = y0, ym = y0;
    it->advance(yp, rate + d, dt);
    it->advance(ym, rate - d, dt);
    const double fd = (yp.stress - ym.stress) / (2 * d * dt);
    BOOST_TEST_CONTEXT("strain " << strain) {
      BOOST_TEST(Et == fd, boost::test_tools::tolerance(1e-5));
      BOOST_TEST(Et < m.modulus(y));  // softer than the elastic modulus
      if (strain < 0.05) BOOST_TEST(Et < 0.5 * m.modulus(y));  // stiff transformation flow
    }
  }
}

BOOST_DATA_TEST_CASE(failure_is_a_solver_error_and_keeps_the_state, bdata::make(sundials_names()), name) {
  const Model1D m(preset("niti-tension"), Physics{true, true, false});
  PointIntegratorOptions o;
  o.max_steps = 2;
  auto it = make_point_integrator(name, m, o);
  State1D y{420e6, 0.01, 0.6e6, 0.0, 0.0, 0.0};
  const State1D y0 = y;
  try {
    it->advance(y, 1000.0, 1e-3);  // far too long for two steps
    BOOST_FAIL("no throw");
  } catch (const SolverError& e) {
    BOOST_TEST(e.solver() == name);
    BOOST_TEST(e.flag() < 0);
    BOOST_TEST(e.flag_name().find("TOO_MUCH_WORK") != std::string::npos);
  }
  BOOST_TEST(y.stress == y0.stress);
  BOOST_TEST(y.eps_tr == y0.eps_tr);
}
