// Model1D: presets, thresholds, analytic Jacobian against central finite differences,
// dissipation along random strain paths.
#define BOOST_TEST_MODULE material
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <random>

#include "smawave/core/error.hpp"
#include "smawave/material/model.hpp"

using namespace smawave;
namespace tt = boost::test_tools;

BOOST_AUTO_TEST_CASE(presets_are_the_tables) {
  const auto t = preset("niti-tension");
  BOOST_TEST(t.E_A == 53453e6);
  BOOST_TEST(t.sigma_y0_p == 730e6);
  BOOST_TEST(t.k1 == 400e6);
  BOOST_TEST(t.k2 == 600.0);
  const auto c = preset("niti-compression");
  BOOST_TEST(c.E_M == 19280e6);
  BOOST_TEST(c.sigma_s0_tr == 409e6);
  BOOST_TEST(c.C_A == 0.0);
  BOOST_TEST(c.eps_m == 0.034);
  BOOST_TEST(c.m == 250.0);
  BOOST_TEST(c.R1 == 50e6);
  BOOST_REQUIRE_THROW(preset("niti-torsion"), InputError);
  BOOST_TEST(preset_names().size() == 2u);
}

BOOST_AUTO_TEST_CASE(thresholds_eq22) {
  auto p = preset("niti-tension");
  Model1D m(p, Physics{});
  const auto th = m.thresholds(500.0);
  BOOST_TEST(th.sigma_s == 380e6 * (1 + 0.038 * std::log(500.0)), tt::tolerance(1e-14));
  BOOST_TEST(th.sigma_f == 552e6 * (1 + 0.075 * 500.0), tt::tolerance(1e-14));
  BOOST_TEST(th.sigma_y == 730e6 * (1 + 0.012 * std::log(500.0)), tt::tolerance(1e-14));
  // below the reference rate: floored at eps_dot_0
  BOOST_TEST(m.thresholds(0.01).sigma_s == 380e6, tt::tolerance(1e-14));
  // temperature: m1 = C_A / sigma_s0, m2 = C_M / sigma_f0
  p.temperature = p.T0 + 10.0;
  Model1D mt(p, Physics{true, true, false});
  BOOST_TEST(mt.thresholds(1e3).sigma_s == 380e6 + 10 * 3.7e6, tt::tolerance(1e-14));
  BOOST_TEST(mt.thresholds(1e3).sigma_f == 552e6 + 10 * 5.4e6, tt::tolerance(1e-14));
  BOOST_TEST(mt.thresholds(1e3).sigma_y == 730e6, tt::tolerance(1e-14));
}

namespace {
// States in each regime (tension preset, rate-independent thresholds).
std::vector<State1D> probe_states() {
  return {
      {100e6, 0.0, 0.0, 0.0, 0.0, 0.0},                 // austenite elastic
      {420e6, 0.01, 0.6e6, 0.0, 0.0, 0.0},              // transforming
      {-470e6, -0.02, -0.7e6, 0.0, 0.0, 0.0},           // transforming, compression
      {560e6, 0.030, 0.9e6, 0.0, 0.0, 0.0},             // transforming near the end
      {800e6, 0.0445, 1.0e6, 0.003, 0.4e6, 60e6},       // plastic (n = 1, tr blocked)
      {700e6, 0.040, 0.95e6, 0.001, 0.2e6, 20e6},       // mixed: both flowing
  };
}
}  // namespace

BOOST_AUTO_TEST_CASE(jacobian_matches_finite_differences) {
  for (const char* name : {"niti-tension", "niti-compression"}) {
    for (bool rd : {false, true}) {
      auto p = preset(name);
      p.sigma_y0_p = 650e6;  // lets the "mixed" probe have both flows on in both presets
      Model1D m(p, Physics{true, true, rd});
      for (const auto& y0 : probe_states()) {
        for (double eps_dot : {1000.0, -300.0}) {
          Jacobian6 J;
          m.jacobian(y0, eps_dot, J);
          const auto y = y0.pack();
          // relative step per component, scaled by its typical size
          const std::array<double, 6> scale = {1e8, 1e-2, 1e6, 1e-3, 1e6, 1e7};
          for (int j = 0; j < 6; ++j) {
            const double h = 1e-6 * scale[j];
            auto yp = y, ym = y;
            yp[j] += h;
            ym[j] -= h;
            State1D fp, fm;
            m.rates(State1D::unpack(yp.data()), eps_dot, fp);
            m.rates(State1D::unpack(ym.data()), eps_dot, fm);
            const auto a = fp.pack(), b = fm.pack();
            State1D f0;
            m.rates(y0, eps_dot, f0);
            const auto c = f0.pack();
            for (int i = 0; i < 6; ++i) {
              const double fd = (a[i] - b[i]) / (2 * h);
              // row scale: |f_i| over one unit of y_j
              const double ref = std::abs(J[i][j]) + std::abs(c[i]) / scale[j] + 1e-30;
              BOOST_TEST_CONTEXT(name << " rd=" << rd << " sigma=" << y0.stress
                                      << " eps_dot=" << eps_dot << " J[" << i << "][" << j
                                      << "]") {
                BOOST_TEST(std::abs(J[i][j] - fd) <= 1e-5 * ref);
              }
            }
          }
        }
      }
    }
  }
}

BOOST_AUTO_TEST_CASE(flows_switch_off_with_physics) {
  const auto p = preset("niti-tension");
  const State1D y{800e6, 0.044, 1.0e6, 0.003, 0.4e6, 60e6};
  State1D d;
  Model1D none(p, Physics{false, false, true});
  none.rates(y, 1000.0, d);
  BOOST_TEST(d.eps_tr == 0.0);
  BOOST_TEST(d.eps_p == 0.0);
  BOOST_TEST(d.stress == p.E_M * 1000.0);
  Model1D both(p, Physics{true, true, false});
  both.rates(y, 1000.0, d);
  BOOST_TEST(d.eps_tr == 0.0);  // n = 1: transformation blocked in the increasing direction
  BOOST_TEST(d.eps_p > 0.0);
  BOOST_TEST(stage_name(both.stage(y, 1000.0)) == "plastic");
  // reversing the stress at n = 1 is not blocked
  const State1D yr{-600e6, 0.044, 1.0e6, 0.0, 0.0, 0.0};
  both.rates(yr, -1000.0, d);
  BOOST_TEST(d.eps_tr < 0.0);
}

BOOST_AUTO_TEST_CASE(dissipation_nonnegative_on_random_paths) {
  std::mt19937 gen(12345);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (const char* name : {"niti-tension", "niti-compression"}) {
    Model1D m(preset(name), Physics{true, true, false});
    for (int path = 0; path < 20; ++path) {
      State1D y;
      const double dt = 2e-9;
      double rate = 2000.0 * u(gen);
      int flowing = 0;
      for (int k = 0; k < 40000; ++k) {
        if (k % 4000 == 0) rate = 3000.0 * u(gen);
        // Forward Euler (stable: dt times the largest rate eigenvalue is < 0.1); a two-stage
        // method stalls at the n = 1 kink, where the flow switches off between its stages.
        State1D d1;
        m.rates(y, rate, d1);
        auto v = y.pack();
        const auto a = d1.pack();
        for (int i = 0; i < 6; ++i) v[i] += dt * a[i];
        y = State1D::unpack(v.data());
        const double D = m.dissipation_rate(y, rate);
        if (D > 0.0) ++flowing;
        BOOST_TEST_REQUIRE(D >= 0.0);
        BOOST_TEST_REQUIRE(std::isfinite(y.stress));
      }
      BOOST_TEST_CONTEXT(name << " path " << path) { BOOST_TEST(flowing > 0); }
    }
  }
}

BOOST_AUTO_TEST_CASE(energy_balance_closes_with_hypoelastic_power) {
  // sigma eps_dot = dU/dt + D + P_h, checked by central differences along a loading path.
  Model1D m(preset("niti-tension"), Physics{true, true, false});
  State1D y;
  const double rate = 1000.0, dt = 1e-9;
  int checked = 0;
  for (int k = 0; k < 100000; ++k) {
    State1D d;
    m.rates(y, rate, d);
    auto v = y.pack();
    const auto a = d.pack();
    auto yp = v, ym = v;
    const double h = 1e-10;
    for (int i = 0; i < 6; ++i) { yp[i] += h * a[i]; ym[i] -= h * a[i]; }
    const double dU = (m.stored_energy(State1D::unpack(yp.data())) -
                       m.stored_energy(State1D::unpack(ym.data()))) / (2 * h);
    const double lhs = y.stress * rate;
    const double rhs = dU + m.dissipation_rate(y, rate) + m.hypoelastic_power(y, rate);
    if (k % 1000 == 0 && std::abs(y.eps_tr) > 1e-4 && std::abs(y.eps_tr) < 0.043) {
      BOOST_TEST(std::abs(lhs - rhs) <= 1e-5 * std::abs(lhs));
      ++checked;
    }
    for (int i = 0; i < 6; ++i) v[i] += dt * a[i];
    y = State1D::unpack(v.data());
  }
  BOOST_TEST(checked > 5);
}

BOOST_AUTO_TEST_CASE(zero_hardening_moduli_give_finite_energies) {
  // The bilinear verification materials set k1 = 0 (no transformation back stress); the back
  // stress then stays 0 and its energy terms are 0, not 0/0 (a NaN here stopped every MOL
  // integrator on verify_bilinear_* the moment the first cell transformed).
  auto p = preset("niti-tension");
  p.k1 = 0.0;
  p.k3 = 0.0;
  p.R1 = 0.0;
  Model1D m(p, Physics{true, true, false});
  const State1D tr{450e6, 0.01, 0.0, 0.0, 0.0, 0.0};
  const double Dtr = m.dissipation_rate(tr, 1000.0);
  BOOST_TEST(std::isfinite(Dtr));
  BOOST_TEST(Dtr > 0.0);
  const State1D pl{900e6, 0.043, 0.0, 0.001, 0.0, 0.0};
  const double Dpl = m.dissipation_rate(pl, 1000.0);
  BOOST_TEST(std::isfinite(Dpl));
  BOOST_TEST(Dpl > 0.0);
  BOOST_TEST(std::isfinite(m.stored_energy(tr)));
  BOOST_TEST(std::isfinite(m.stored_energy(pl)));
  BOOST_TEST(m.stored_energy(tr) == 0.5 * 450e6 * 450e6 / m.modulus(tr), tt::tolerance(1e-12));
}
