// Regression (issue [point-speed]): on the stiff scene of cases/stiff_mol.toml at z_scale 1e-3
// (Z1 = 100 Pa, Z2 = 1.7 kPa; the study's point path: 1000 1/s to strain 0.06 in calls of
// 0.1 us, rtol 1e-5) arkode-dirk failed with ARK_CONV_FAILURE at t = 9.5e-14 s of a call that
// starts 1e-5 below eps_m with F_tr = 0.64 MPa (lambda_tr ~ 2.6e14 1/s): no stage solution
// exists below the saturation kink, and cvode-bdf failed with CV_CONV_FAILURE. The rescue's
// last resort (one return-map step over dt / 1024, then the method; SundialsBase::relaxed in
// src/point/sundials_integrators.cpp) carries both through.
#include <boost/test/data/test_case.hpp>
#include <boost/test/unit_test.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "smawave/point/integrator.hpp"

using namespace smawave;
namespace bdata = boost::unit_test::data;

namespace {
struct Path {
  std::vector<double> stress;
  PointStats st;
  State1D end;
};

Path drive(const std::string& method) {
  MaterialParams p = preset("niti-tension");
  p.Z1 = 0.1e6 * 1e-3;
  p.Z2 = 1.7e6 * 1e-3;
  const Model1D m(p, Physics{true, true, false});
  PointIntegratorOptions o;
  o.rtol = 1e-5;  // the study's point_options(): atol scaled with rtol
  for (auto& a : o.atol) a *= o.rtol / PointIntegratorOptions{}.rtol;
  auto integ = make_point_integrator(method, m, o);
  Path out;
  PointHint hint;
  for (int i = 0; i < 600; ++i) {
    integ->advance(out.end, 1000.0, 1e-7, &hint);
    out.stress.push_back(out.end.stress);
  }
  out.st = integ->stats();
  return out;
}
}  // namespace

BOOST_DATA_TEST_CASE(sundials_methods_are_rescued_at_z_scale_1e_3,
                     bdata::make({std::string("arkode-dirk"), std::string("cvode-bdf")}), method) {
  Path rm, run;
  BOOST_REQUIRE_NO_THROW(rm = drive("return-map"));
  BOOST_REQUIRE_NO_THROW(run = drive(method));
  double err = 0.0, peak = 0.0;
  for (std::size_t i = 0; i < rm.stress.size(); ++i) {
    BOOST_TEST(std::isfinite(run.stress[i]));
    err = std::max(err, std::abs(run.stress[i] - rm.stress[i]));
    peak = std::max(peak, std::abs(rm.stress[i]));
  }
  BOOST_TEST_MESSAGE(method << ": error " << err / peak << " against the return map, "
                            << run.st.not_converged << " rescued calls");
  BOOST_TEST(run.st.not_converged >= 1);  // the path needed the rescue
  BOOST_TEST(run.end.eps_tr == 0.044);    // saturated (eps_m of the preset)
  // measured: arkode-dirk 4e-4, cvode-bdf 8e-2 (its order-1 restarts; "inaccurate" in the study)
  BOOST_TEST(err / peak < (method == "arkode-dirk" ? 1e-2 : 0.15));
}
