// The 1D form of Model1D is the uniaxial-stress reduction of the tensor model: integrated with
// the same explicit steps along the same strain path, sigma_11 of the tensor form and sigma of
// the 1D form agree within 1e-6 relative (in practice to rounding), and the tensor back stress
// obeys a = (3/2) A_11.
#include <boost/test/unit_test.hpp>

#include <cmath>

#include "smawave/material/tensor.hpp"

using namespace smawave;

namespace {
struct Case {
  const char* preset;
  bool rate_dependence;
  double sign;  // +1 tension, -1 compression
};

void run(const Case& c) {
  auto p = preset(c.preset);
  p.nominal_strain_rate = 1000.0;
  const Physics ph{true, true, c.rate_dependence};
  const Model1D m1(p, ph);
  const TensorModel mt(p, ph);
  State1D y;
  TensorState Y;
  const double dt = 2e-9;
  double max_rel = 0.0, max_lat = 0.0, max_a = 0.0, peak = 0.0;
  int stages_seen = 0;
  bool seen[5] = {false, false, false, false, false};
  const int n_load = 60000, n_unload = 20000;  // to |strain| 0.12, then back by 0.04
  for (int k = 0; k < n_load + n_unload; ++k) {
    const double rate = c.sign * (k < n_load ? 1000.0 : -1000.0);
    State1D d;
    m1.rates(y, rate, d);
    TensorState D;
    mt.uniaxial_rates(Y, rate, D);
    auto v = y.pack();
    const auto a = d.pack();
    for (int i = 0; i < 6; ++i) v[i] += dt * a[i];
    y = State1D::unpack(v.data());
    Y.stress += dt * D.stress;
    Y.eps_tr += dt * D.eps_tr;
    Y.A += dt * D.A;
    Y.eps_p += dt * D.eps_p;
    Y.B += dt * D.B;
    Y.R += dt * D.R;
    peak = std::max(peak, std::abs(y.stress));
    max_rel = std::max(max_rel, std::abs(Y.stress(0, 0) - y.stress));
    const double lat = std::max({std::abs(Y.stress(1, 1)), std::abs(Y.stress(2, 2)),
                                 std::abs(Y.stress(0, 1)), std::abs(Y.stress(1, 2))});
    max_lat = std::max(max_lat, lat);
    max_a = std::max(max_a, std::abs(1.5 * Y.A(0, 0) - y.a) + std::abs(1.5 * Y.B(0, 0) - y.b));
    const int s = static_cast<int>(m1.stage(y, rate));
    if (!seen[s]) { seen[s] = true; ++stages_seen; }
  }
  max_rel /= peak;
  BOOST_TEST_CONTEXT(c.preset << " rate_dependence=" << c.rate_dependence) {
    BOOST_TEST(max_rel <= 1e-6);
    BOOST_TEST(max_lat <= 1e-9 * peak);
    BOOST_TEST(max_a <= 1e-6 * 1e6);                // back stresses saturate near 1 MPa
    BOOST_TEST(std::abs(Y.eps_p(0, 0) - y.eps_p) <= 1e-9);
    BOOST_TEST(std::abs(Y.eps_tr(0, 0) - y.eps_tr) <= 1e-9);
    BOOST_TEST(std::abs(Y.eps_tr(1, 1) + 0.5 * y.eps_tr) <= 1e-9);  // isochoric flow
    BOOST_TEST(stages_seen >= 3);  // austenite, transformation, and at least one more
    BOOST_TEST(peak > 500e6);
  }
}
}  // namespace

BOOST_AUTO_TEST_CASE(uniaxial_tensor_equals_1d) {
  for (const Case c : {Case{"niti-tension", false, 1.0}, Case{"niti-tension", true, 1.0},
                       Case{"niti-compression", false, -1.0},
                       Case{"niti-compression", true, -1.0}})
    run(c);
}
