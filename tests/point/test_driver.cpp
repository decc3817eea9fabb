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
// (compression). Rate-independent estimate with the hypoelastic law (docs/model.md):
//   start = eps_m + sigma_s / E_A + (sigma_f - sigma_s) ln(E_A / E_M) / (E_A - E_M)
//   end   = start + (sigma_y0 - sigma_f) / E_M
// (tension 0.0579 .. 0.0771, compression 0.0503 .. 0.1020). The viscous overstress at 1000 1/s
// (about Z1 at the end of transformation) shifts the start later by under 0.001 and the end
// earlier (the stage starts at a stress above sigma_f): asserted within [-0.0015, +0.0012]
// of the estimate. The paper's 0.055 / 0.05 starts match eps_m + sigma_f / E_A instead (0.0543,
// 0.0489): see docs/model.md. With the rate-dependent thresholds of eq. (22b) at 1000 1/s the
// tension C2 = 0.075 raises sigma_f to 42 GPa: no martensite stage at all.
BOOST_AUTO_TEST_CASE(martensite_elastic_stage_span) {
  auto estimate = [](const MaterialParams& p) {
    const double start = p.eps_m + p.sigma_s0_tr / p.E_A +
                         (p.sigma_f0_tr - p.sigma_s0_tr) * std::log(p.E_A / p.E_M) / (p.E_A - p.E_M);
    return std::pair{start, start + (p.sigma_y0_p - p.sigma_f0_tr) / p.E_M};
  };
  for (auto [name, peak] : {std::pair{"niti-tension", 0.12}, std::pair{"niti-compression", -0.12}}) {
    const auto [lo, hi] = martensite_span(drive(name, false, peak));
    const auto [elo, ehi] = estimate(preset(name));
    BOOST_TEST_MESSAGE(name << " martensite elastic: " << lo << " .. " << hi << " (estimate "
                            << elo << " .. " << ehi << ")");
    BOOST_TEST_CONTEXT(name) {
      BOOST_TEST(lo - elo >= -0.0002);
      BOOST_TEST(lo - elo <= 0.0012);
      BOOST_TEST(hi - ehi >= -0.0015);
      BOOST_TEST(hi - ehi <= 0.0012);
    }
  }
  const auto t = martensite_span(drive("niti-tension", false, 0.12));
  const auto c = martensite_span(drive("niti-compression", false, -0.12));
  BOOST_TEST(c.second - c.first > 2.0 * (t.second - t.first));  // compression's is longer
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
  path.control = PathControl::stress;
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

// point.control is an enum (an unknown name is refused at load under point.control: tests/io/
// test_case.cpp, bad_choices_name_their_key; tests/cli/test_cli.cpp); the load also refuses a
// zero peak or fewer than 2 samples under their keys (tests/cli/test_bad_input.cpp), so a path
// that reaches the driver with one was built wrong in code.
BOOST_AUTO_TEST_CASE(bad_paths_are_internal_errors) {
  const Model1D m(preset("niti-tension"), Physics{});
  auto it = make_point_integrator("return-map", m, PointIntegratorOptions{});
  PointPath p;
  BOOST_TEST(name_of(p.control) == "strain");
  BOOST_TEST((parse_name<PathControl>("stress") == PathControl::stress));
  BOOST_REQUIRE_THROW(parse_name<PathControl>("torque", "point.control"), InputError);
  p.control = PathControl::stress;
  p.stress_max = 0.0;
  BOOST_REQUIRE_THROW(drive_point(m, *it, p, 6450.0), InternalError);
  p.control = PathControl::strain;
  p.samples = 1;
  BOOST_REQUIRE_THROW(drive_point(m, *it, p, 6450.0), InternalError);
}
