// Regression (issues [mol-speed], [point-speed]): the return map at zero strain rate from a
// large elastic trial with a tiny overstress scale, the relaxation step of the MOL `split`
// integrator on cases/stiff_transformation.toml. The Newton iteration used to cycle between an
// inverted-form overshoot far past the threshold and a halving of g back below it, and the
// step was halved 30 times before the run failed (NOT_CONVERGED at t = 4.4e-16 s). With the
// bracketed (bisection-Newton) safeguard one step converges, whatever Z and h.
#define BOOST_TEST_MODULE point_stiff
#include <boost/test/data/test_case.hpp>
#include <boost/test/unit_test.hpp>

#include <cmath>

#include "smawave/point/integrator.hpp"

using namespace smawave;
namespace bdata = boost::unit_test::data;

namespace {
// The scene of cases/stiff_transformation.toml: transformation only, bilinear, Z1 given.
Model1D stiff_model(double Z1) {
  MaterialParams p = preset("niti-tension");
  p.E_A = p.E_M = 60e9;
  p.sigma_s0_tr = 300e6;
  p.sigma_f0_tr = 500e6;
  p.eps_m = 0.04;
  p.k1 = 0.0;
  p.Z1 = Z1;
  return Model1D(p, Physics{true, false, false});
}

struct Relaxed {
  State1D y;
  PointStats st;
};

Relaxed relax(double Z1, double dt, double trial) {
  const Model1D m = stiff_model(Z1);
  auto rm = make_point_integrator("return-map", m, PointIntegratorOptions{});
  Relaxed r;
  r.y.stress = trial;
  rm->advance(r.y, 0.0, dt);
  r.st = rm->stats();
  return r;
}
}  // namespace

// 700 MPa trial, Z1 = 0.01 MPa, zero strain rate: one backward-Euler step (no halving), a few
// Newton iterations, and the state solves the backward-Euler equations of that step.
BOOST_DATA_TEST_CASE(return_map_relaxes_a_700_MPa_trial_with_tiny_Z_without_halvings,
                     bdata::make({4.4e-16, 1e-12, 1e-9, 1e-7, 1e-6}), dt) {
  const double Z1 = 0.01e6;
  Relaxed r;
  BOOST_REQUIRE_NO_THROW(r = relax(Z1, dt, 700e6));
  BOOST_TEST_MESSAGE("dt " << dt << ": sigma " << r.y.stress / 1e6 << " MPa, eps_tr " << r.y.eps_tr
                           << ", " << r.st.nonlin_iters << " Newton iterations");
  BOOST_TEST(r.st.not_converged == 0);
  BOOST_TEST(r.st.steps == 1);          // no sub-steps
  BOOST_TEST(r.st.nonlin_iters <= 25);  // bisection-Newton on a bracket, not max_iters = 50
  // the backward-Euler equations: sigma = 700 MPa - E g, g = h rate_ref <F/Z>^3
  const Model1D m = stiff_model(Z1);
  const auto th = m.thresholds_for(0.0);
  const double g = r.y.eps_tr, nn = g / 0.04;
  BOOST_TEST(g > 0.0);
  BOOST_TEST(r.y.stress == 700e6 - 60e9 * g, boost::test_tools::tolerance(1e-12));
  const double F = r.y.stress - ((1.0 - nn) * th.sigma_s + nn * th.sigma_f);
  BOOST_TEST(F > 0.0);
  const double rate = 1000.0 * std::pow(F / Z1, 3.0);  // preset rate_ref = 1000 1/s
  BOOST_TEST(g == dt * rate, boost::test_tools::tolerance(1e-6));
}

// The old behaviour: with Z1 <= 0.1 MPa these relaxation steps threw NOT_CONVERGED after 30
// halvings (or needed sub-steps). Every Z from 1000 times below Table 2 to Table 2, and steps
// from 1 fs to 1 us, must converge in one step.
BOOST_DATA_TEST_CASE(return_map_never_halves_the_relaxation_step,
                     bdata::make({0.01e6, 0.1e6, 1e6, 10e6}) *
                         bdata::make({1e-15, 1e-12, 1e-9, 1e-7, 1e-6}) *
                         bdata::make({350e6, 700e6, 1500e6}),
                     Z1, dt, trial) {
  Relaxed r;
  BOOST_REQUIRE_NO_THROW(r = relax(Z1, dt, trial));
  BOOST_TEST(r.st.not_converged == 0);
  BOOST_TEST(r.st.steps == 1);
  BOOST_TEST(r.y.stress < trial);
  BOOST_TEST(r.y.stress > 300e6);  // never relaxes below sigma_s (backward Euler from above)
}
