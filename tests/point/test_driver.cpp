// Point driver: strain and stress control, unloading, speeds, backbone, and the martensite
// elastic stage of the paper's section 3.3.
#include <boost/test/unit_test.hpp>

#include <cmath>

#include "smawave/core/error.hpp"
#include "smawave/core/units.hpp"
#include "smawave/point/driver.hpp"
#include "print.hpp"

using namespace smawave;

namespace {
// Strain range of the martensite elastic stage on loading (first and last row).
std::pair<double, double> martensite_span(const std::vector<PointRow>& rows) {
  double lo = 0.0, hi = 0.0;
  bool found = false;
  for (const auto& r : rows) {
    if (r.stage != Stage::martensite_elastic) continue;
    if (!found) lo = r.strain;
    hi = r.strain;
    found = true;
  }
  return {std::abs(lo), std::abs(hi)};
}

std::vector<PointRow> drive(const char* preset_name, bool rate_dependence, double strain_max,
                            int samples = 1201) {
  auto p = preset(preset_name);
  p.nominal_strain_rate = 1000.0;
  const Model1D m(p, Physics{true, true, rate_dependence});
  auto it = make_point_integrator("return-map", m, PointIntegratorOptions{});
  PointPath path;
  path.strain_max = strain_max;
  path.samples = samples;
  return drive_point(m, *it, path, 6450.0);
}
}  // namespace

// Section 3.3: the martensite elastic stage spans strain ~0.055-0.07 (tension) and ~0.05-0.1
// (compression). With Tables 2 and 3 and rate-independent thresholds it comes out at
// 0.0583-0.0757 and 0.0495-0.1023 (docs/model.md derives both): asserted within +-0.005.
// With the rate-dependent thresholds of eq. (22b) at 1000 1/s the tension C2 = 0.075 raises
// sigma_f to 42 GPa, the transformation never completes and there is no martensite stage.
BOOST_AUTO_TEST_CASE(martensite_elastic_stage_span) {
  const auto [t_lo, t_hi] = martensite_span(drive("niti-tension", false, 0.12));
  BOOST_TEST_MESSAGE("tension martensite elastic: " << t_lo << " .. " << t_hi);
  BOOST_TEST(std::abs(t_lo - 0.0583) <= 0.005);
  BOOST_TEST(std::abs(t_hi - 0.0757) <= 0.005);
  const auto [c_lo, c_hi] = martensite_span(drive("niti-compression", false, -0.12));
  BOOST_TEST_MESSAGE("compression martensite elastic: " << c_lo << " .. " << c_hi);
  BOOST_TEST(std::abs(c_lo - 0.0495) <= 0.005);
  BOOST_TEST(std::abs(c_hi - 0.1023) <= 0.005);
  // the paper's statement that compression's stage is the longer one
  BOOST_TEST(c_hi - c_lo > 2.0 * (t_hi - t_lo));
  const auto rd = martensite_span(drive("niti-tension", true, 0.12));
  BOOST_TEST(rd.first == 0.0);
  BOOST_TEST(rd.second == 0.0);
}

BOOST_AUTO_TEST_CASE(strain_control_rows_and_speeds) {
  const auto rows = drive("niti-tension", false, 0.12, 241);
  BOOST_TEST(rows.size() == 241u);
  BOOST_TEST(rows.front().strain == 0.0);
  BOOST_TEST(rows.back().strain == 0.12, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(rows.back().t == 0.12 / 1000.0, boost::test_tools::tolerance(1e-12));
  // austenite elastic rows: bar speed sqrt(E_A / rho)
  BOOST_TEST(rows[2].stage == Stage::austenite_elastic);
  BOOST_TEST(rows[2].speed == units::bar_speed(53453e6, 6450.0), boost::test_tools::tolerance(1e-9));
  bool saw[5] = {false, false, false, false, false};
  for (const auto& r : rows) saw[static_cast<int>(r.stage)] = true;
  BOOST_TEST(saw[static_cast<int>(Stage::transformation)]);
  BOOST_TEST(saw[static_cast<int>(Stage::martensite_elastic)]);
  BOOST_TEST(saw[static_cast<int>(Stage::plastic)]);
}

BOOST_AUTO_TEST_CASE(unload_returns_to_zero_stress) {
  const Model1D m(preset("niti-tension"), Physics{true, true, false});
  auto it = make_point_integrator("cvode-bdf", m, PointIntegratorOptions{});
  PointPath path;
  path.strain_max = 0.07;  // in the martensite elastic stage: unloading with E_M throughout
  path.samples = 141;
  path.unload = true;
  const auto rows = drive_point(m, *it, path, 6450.0);
  BOOST_REQUIRE(rows.size() > 141u);
  const auto& peak = rows[140];
  const auto& last = rows.back();
  BOOST_TEST(std::abs(last.stress) <= 1e-9 * peak.stress);
  // no reverse transformation: the residual strain is peak strain - sigma_peak / E_M
  BOOST_TEST(last.strain == peak.strain - peak.stress / m.params().E_M,
             boost::test_tools::tolerance(1e-6));
  BOOST_TEST(last.eps_tr == peak.eps_tr);
}

BOOST_AUTO_TEST_CASE(stress_control_reaches_the_target) {
  const Model1D m(preset("niti-compression"), Physics{true, true, false});
  auto it = make_point_integrator("return-map", m, PointIntegratorOptions{});
  PointPath path;
  path.control = "stress";
  path.stress_max = -800e6;
  path.strain_rate = 1000.0;
  path.samples = 101;
  const auto rows = drive_point(m, *it, path, 6450.0);
  BOOST_TEST(rows.back().stress == -800e6, boost::test_tools::tolerance(1e-8));
  BOOST_TEST(rows.back().t == 800e6 / (m.params().E_A * 1000.0), boost::test_tools::tolerance(1e-12));
  BOOST_TEST(rows.back().n == 1.0);  // 800 MPa > sigma_f: transformed
  for (std::size_t i = 1; i < rows.size(); ++i)
    BOOST_TEST_REQUIRE(rows[i].stress == -800e6 * static_cast<double>(i) / 100.0,
                       boost::test_tools::tolerance(1e-8));
}

BOOST_AUTO_TEST_CASE(backbone_is_monotone) {
  const Model1D m(preset("niti-tension"), Physics{});
  auto it = make_point_integrator("return-map", m, PointIntegratorOptions{});
  const auto bb = backbone(m, *it, 1000.0, 0.12, 200);
  BOOST_TEST(bb.size() == 200u);
  BOOST_TEST(bb.front().first == 0.0);
  BOOST_TEST(bb.front().second == 0.0);
  for (std::size_t i = 1; i < bb.size(); ++i) {
    BOOST_TEST_REQUIRE(bb[i].first > bb[i - 1].first);
    BOOST_TEST_REQUIRE(bb[i].second >= bb[i - 1].second);
  }
  const auto cb = backbone(m, *it, 1000.0, -0.05, 50);
  BOOST_TEST(cb.back().first == -0.05, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(cb.back().second < 0.0);
}

BOOST_AUTO_TEST_CASE(bad_paths_are_input_errors) {
  const Model1D m(preset("niti-tension"), Physics{});
  auto it = make_point_integrator("return-map", m, PointIntegratorOptions{});
  PointPath p;
  p.control = "torque";
  BOOST_REQUIRE_THROW(drive_point(m, *it, p, 6450.0), InputError);
  p.control = "stress";
  p.stress_max = 0.0;
  BOOST_REQUIRE_THROW(drive_point(m, *it, p, 6450.0), InputError);
  p.control = "strain";
  p.samples = 1;
  BOOST_REQUIRE_THROW(drive_point(m, *it, p, 6450.0), InputError);
}
