// Regression (Fig. 10 precursor): the semi-implicit iteration at MPM steps (dt = 0.1 us) on a
// point loaded through the transformation threshold must follow cvode-bdf and never relax
// below sigma_s while loading. The literal fixed point overshoots at the onset: its first
// iterate h lambda(F(y_n + elastic trial)) exceeded the remaining capacity and was taken as
// "saturates within the step" (the whole eps_m transformed in one step, stress drop).
#include <boost/test/data/test_case.hpp>
#include <boost/test/unit_test.hpp>

#include <algorithm>
#include <cmath>

#include "smawave/point/integrator.hpp"

using namespace smawave;
namespace bdata = boost::unit_test::data;

namespace {
struct Run {
  double max_diff = 0.0;   // Pa, max |sigma - sigma_bdf| over the steps
  double min_after = 1e300; // Pa, min stress once sigma_s was reached
  double sigma_s = 0.0;
};

Run drive(double rate, double dt, int steps, bool front) {
  const Model1D m(preset("niti-tension"), Physics{true, true, false});
  PointIntegratorOptions tight;
  tight.rtol = 1e-10;
  for (auto& a : tight.atol) a *= 1e-4;
  auto si = make_point_integrator("semi-implicit", m, PointIntegratorOptions{});
  auto ref = make_point_integrator("cvode-bdf", m, tight);
  Run r;
  r.sigma_s = m.thresholds_for(rate).sigma_s;
  // start on the threshold: the elastic path to sigma_s
  State1D y;
  y.stress = r.sigma_s * (1.0 - 1e-6);
  State1D z = y;
  PointHint h;
  bool reached = false;
  for (int k = 0; k < steps; ++k) {
    const double r_k = front && k < 5 ? 3e4 : rate;
    si->advance(y, r_k, dt);
    ref->advance(z, r_k, dt, &h);
    r.max_diff = std::max(r.max_diff, std::abs(y.stress - z.stress));
    if (z.stress >= r.sigma_s) reached = true;
    if (reached) r.min_after = std::min(r.min_after, y.stress);
  }
  return r;
}
}  // namespace

// Constant strain rate from the threshold, and a front (30,000 1/s for 5 steps, then the rate).
BOOST_DATA_TEST_CASE(semi_implicit_follows_bdf_through_the_transformation_onset,
                     bdata::make({1000.0, 5000.0}) * bdata::make({1e-7, 5e-7}) *
                         bdata::make({false, true}),
                     rate, dt, front) {
  const Run r = drive(rate, dt, 300, front);
  BOOST_TEST_MESSAGE("rate " << rate << " dt " << dt << " front " << front << ": max |d sigma| "
                             << r.max_diff / 1e6 << " MPa, min " << r.min_after / 1e6
                             << " MPa, sigma_s " << r.sigma_s / 1e6 << " MPa");
  BOOST_TEST(r.max_diff < (dt < 2e-7 ? 3e6 : 6e6));  // backward Euler: O(h)
  BOOST_TEST(r.min_after >= r.sigma_s);
}
