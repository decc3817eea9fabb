// Batched point integration (PointIntegratorOptions::batch, advance_batch): the states agree
// with one solve per point, the error at a tolerance is no larger than the per-point error on
// the Fig. 8 and Fig. 16 paths (worst-point error control), elastic and switching points are
// handled, calls are counted once.
#define BOOST_TEST_MODULE point_batch
#include <boost/test/unit_test.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "smawave/core/registry.hpp"
#include "smawave/point/integrator.hpp"

using namespace smawave;

namespace {

struct Path {
  const char* preset;
  double rate;     // 1/s, signed
  double strain;   // end strain
};

// n points on the same path at strain rates spread by +-20 % around `rate`, advanced by calls
// of dt = 0.1 us until the slowest reaches the end strain; returns the stress history of every
// point at every call (point-major).
std::vector<double> run(const Model1D& m, std::string_view name, const PointIntegratorOptions& o,
                        bool batched, const Path& p, int n, int calls) {
  auto it = make_point_integrator(name, m, o);
  std::vector<State1D> y(static_cast<std::size_t>(n));
  std::vector<double> rate(static_cast<std::size_t>(n));
  std::vector<PointHint> h(static_cast<std::size_t>(n));
  std::vector<State1D*> yp;
  std::vector<PointHint*> hp;
  for (int i = 0; i < n; ++i) {
    rate[static_cast<std::size_t>(i)] = p.rate * (0.8 + 0.4 * i / std::max(1, n - 1));
    yp.push_back(&y[static_cast<std::size_t>(i)]);
    hp.push_back(&h[static_cast<std::size_t>(i)]);
  }
  PointHint bh;
  std::vector<double> out;
  for (int k = 0; k < calls; ++k) {
    if (batched)
      it->advance_batch(yp.data(), rate.data(), hp.data(), yp.size(), 1e-7, &bh);
    else
      for (int i = 0; i < n; ++i)
        it->advance(y[static_cast<std::size_t>(i)], rate[static_cast<std::size_t>(i)], 1e-7,
                    &h[static_cast<std::size_t>(i)]);
    for (const auto& s : y) out.push_back(s.stress);
  }
  BOOST_TEST(it->stats().calls == static_cast<long>(n) * calls);
  return out;
}

double max_rel(const std::vector<double>& a, const std::vector<double>& ref) {
  double e = 0.0, s = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    e = std::max(e, std::abs(a[i] - ref[i]));
    s = std::max(s, std::abs(ref[i]));
  }
  return e / s;
}

PointIntegratorOptions opts(double rtol, bool batch, const char* table = "") {
  PointIntegratorOptions o;
  o.butcher_table = table;
  o.rtol = rtol;
  for (auto& a : o.atol) a *= rtol / 1e-6;
  o.batch = batch;
  return o;
}

const Path kFig8{"niti-tension", 1000.0, 0.12};
const Path kFig16{"niti-compression", -3000.0, -0.12};

void compare(const Path& p, bool rate_dependence) {
  const Model1D m(preset(p.preset), Physics{true, true, rate_dependence});
  const int n = 8;
  const int calls = static_cast<int>(std::abs(p.strain / (1.2 * p.rate * 1e-7)));
  const auto ref = run(m, "arkode-dirk", opts(1e-11, false), false, p, n, calls);
  struct Setting {
    const char* name;
    const char* table;
  };
  for (auto [name, table] : {Setting{"arkode-dirk", ""}, Setting{"arkode-dirk", "ARKODE_ESDIRK324L2SA_4_2_3"},
                             Setting{"arkode-dirk", "ARKODE_ESDIRK325L2SA_5_2_3"},
                             Setting{"arkode-erk", ""}, Setting{"cvode-bdf", ""}}) {
    const auto per = run(m, name, opts(1e-6, false, table), false, p, n, calls);
    const auto bat = run(m, name, opts(1e-6, true, table), true, p, n, calls);
    const double ep = max_rel(per, ref), eb = max_rel(bat, ref);
    std::printf("%s %s %s rate_dep=%d: per-point %.3g batched %.3g\n", p.preset, name, table,
                rate_dependence, ep, eb);
    BOOST_TEST_INFO(name << " " << table);
    BOOST_TEST(eb < 1e-3);        // converges to the same path
    BOOST_TEST(eb <= ep * 1.05);  // no larger than per-point at the same tolerance
  }
}

}  // namespace

// The integrators that batch (the registry's trait; point/integrator.hpp).
std::vector<std::string> batchable_names() {
  return names_where(point_integrators(), [](const PointIntegratorEntry& e) { return e.traits.batchable; });
}

BOOST_AUTO_TEST_CASE(batched_error_no_larger_than_per_point_fig8) { compare(kFig8, false); }
BOOST_AUTO_TEST_CASE(batched_error_no_larger_than_per_point_fig16) { compare(kFig16, true); }

BOOST_AUTO_TEST_CASE(batched_tightens_with_the_tolerance) {
  const Model1D m(preset("niti-tension"), Physics{true, true, false});
  const int calls = 400;
  const auto ref = run(m, "arkode-dirk", opts(1e-11, false), false, kFig8, 4, calls);
  for (const auto& name : batchable_names()) {
    const double e6 = max_rel(run(m, name, opts(1e-5, true), true, kFig8, 4, calls), ref);
    const double e9 = max_rel(run(m, name, opts(1e-9, true), true, kFig8, 4, calls), ref);
    BOOST_TEST_INFO(name << " " << e6 << " " << e9);
    BOOST_TEST(e9 < e6);
    BOOST_TEST(e9 < 1e-6);
  }
}

BOOST_AUTO_TEST_CASE(mixed_batch_elastic_onset_plastic) {
  // One elastic point, one that starts to transform within the call, two flowing ones: the
  // batch must give each the state of its own solve.
  const Model1D m(preset("niti-tension"), Physics{true, true, false});
  auto per = make_point_integrator("arkode-dirk", m, opts(1e-10, false));
  State1D a{100e6, 0, 0, 0, 0, 0}, b{379.99e6, 0, 0, 0, 0, 0}, c, d;
  PointHint hc, hd;
  for (int k = 0; k < 300; ++k) per->advance(c, 1000.0, 1e-7, &hc);
  for (int k = 0; k < 1100; ++k) per->advance(d, 1000.0, 1e-7, &hd);
  std::vector<State1D> y0{a, b, c, d};
  const std::vector<double> rate{1000.0, 2000.0, 1100.0, 900.0};
  for (const auto& name : batchable_names()) {
    auto it = make_point_integrator(name, m, opts(1e-9, true));
    std::vector<State1D> y = y0, z = y0;
    std::vector<State1D*> yp{&y[0], &y[1], &y[2], &y[3]};
    // Hints of a step longer than the call: the smooth points (c, d) go into the batch, the
    // onset point (b) alone.
    std::vector<PointHint> h(4, PointHint{1e-6});
    std::vector<PointHint*> hp{&h[0], &h[1], &h[2], &h[3]};
    PointHint bh;
    it->advance_batch(yp.data(), rate.data(), hp.data(), 4, 1e-7, &bh);
    BOOST_TEST(it->stats().calls == 4);
    BOOST_TEST(it->stats().elastic_skips == 1);
    for (std::size_t i = 0; i < 4; ++i) {
      per->advance(z[i], rate[i], 1e-7);
      BOOST_TEST_INFO(name << " point " << i);
      BOOST_TEST(std::abs(y[i].stress - z[i].stress) < 1e-6 * 1e9);
      BOOST_TEST(std::abs(y[i].eps_tr - z[i].eps_tr) < 1e-9);
    }
    BOOST_TEST(y[0].stress == a.stress + m.modulus(a) * 1000.0 * 1e-7);
    // Every inelastic point leaves with its own next step in its hint.
    BOOST_TEST(h[2].h_last != 1e-6);
    BOOST_TEST(h[3].h_last != 1e-6);
  }
}

// cvode-bdf: a batch whose points come back unchanged goes on from its last call (order and
// steps kept: fewer steps than restarting at order 1 every call), and a point changed in between
// (as a rod's cell mix or another integrator would) restarts it.
BOOST_AUTO_TEST_CASE(cvode_goes_on_with_a_stable_batch_and_restarts_after_a_change) {
  const Model1D m(preset("niti-tension"), Physics{true, true, false});
  auto it = make_point_integrator("cvode-bdf", m, opts(1e-6, true));
  auto per = make_point_integrator("arkode-dirk", m, opts(1e-10, false));
  std::vector<State1D> y(4);
  PointHint h0;
  for (int k = 0; k < 400; ++k) per->advance(y[0], 1000.0, 1e-7, &h0);  // transforming
  for (std::size_t i = 1; i < y.size(); ++i) y[i] = y[0];
  const std::vector<double> rate{1000.0, 1050.0, 1100.0, 1150.0};
  std::vector<PointHint> h(y.size());
  std::vector<State1D*> yp;
  std::vector<PointHint*> hp;
  for (std::size_t i = 0; i < y.size(); ++i) {
    yp.push_back(&y[i]);
    hp.push_back(&h[i]);
  }
  PointHint bh;
  const int calls = 20;
  for (int k = 0; k < calls; ++k) it->advance_batch(yp.data(), rate.data(), hp.data(), yp.size(), 1e-7, &bh);
  const PointStats s = it->stats();
  BOOST_TEST(s.continued == calls - 1);
  // Restarting every call (the first call's steps each time) would take about 10 steps a call.
  BOOST_TEST(static_cast<double>(s.steps) / static_cast<double>(s.calls) < 5.0);
  y[2].stress += 1e3;  // changed outside the integrator
  it->advance_batch(yp.data(), rate.data(), hp.data(), yp.size(), 1e-7, &bh);
  BOOST_TEST(it->stats().continued == calls - 1);
  it->advance_batch(yp.data(), rate.data(), hp.data(), yp.size(), 1e-7, &bh);
  BOOST_TEST(it->stats().continued == calls);
}

// A call from a fresh state restarts CVODE at order 1, and its steps (and gamma) grow every step:
// the batched Newton refactors I - gamma J with the call's Jacobian (SUNDIALS' setup rule), so
// one Jacobian per point and call, more factorisations than Jacobians.
BOOST_AUTO_TEST_CASE(batched_cvode_keeps_the_calls_jacobian_when_gamma_changes) {
  const Model1D m(preset("niti-tension"), Physics{true, true, false});
  auto per = make_point_integrator("arkode-dirk", m, opts(1e-10, false));
  State1D base;
  PointHint h0;
  for (int k = 0; k < 400; ++k) per->advance(base, 1000.0, 1e-7, &h0);  // transforming
  const std::size_t n = 8;
  for (const char* name : {"cvode-bdf", "arkode-dirk"}) {
    auto it = make_point_integrator(name, m, opts(1e-6, true));
    std::vector<State1D> y(n, base);
    std::vector<double> rate(n);
    std::vector<PointHint> h(n);
    std::vector<State1D*> yp;
    std::vector<PointHint*> hp;
    for (std::size_t i = 0; i < n; ++i) {
      rate[i] = 1000.0 * (1.0 + 0.02 * static_cast<double>(i));
      yp.push_back(&y[i]);
      hp.push_back(&h[i]);
    }
    PointHint bh;
    it->advance_batch(yp.data(), rate.data(), hp.data(), n, 1e-7, &bh);
    const PointStats s = it->stats();
    BOOST_TEST_INFO(name);
    if (std::string(name) == "cvode-bdf") {
      BOOST_TEST(s.steps > static_cast<long>(n));  // more than one step: gamma changed
      BOOST_TEST(s.jac_evals == static_cast<long>(n));  // one per point and call
      BOOST_TEST(s.lin_setups > s.jac_evals);           // refactored with the kept one
    } else {
      BOOST_TEST(s.lin_setups == s.jac_evals);  // the DIRK takes a fresh one for each LU
    }
  }
}
