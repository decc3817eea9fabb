// Sensitivities and calibration (issue #19): CVODES against differences on the point path and on
// the bilinear scene with its closed-form transformation speed; recovery of known parameters
// from targets the code generates at perturbed values (exact and with noise); an impossible
// target set reported as such; the fitted case runs as it is.
#define BOOST_TEST_MODULE calibrate
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <filesystem>
#include <map>
#include <string>
#include <unistd.h>

#include "smawave/calibrate/calibrate.hpp"
#include "smawave/core/error.hpp"
#include "smawave/io/case.hpp"

using namespace smawave;
using namespace smawave::calibrate;

namespace {

const std::string kBilinear = std::string(SMAWAVE_SOURCE_DIR) + "/cases/verify_bilinear_soft.toml";

CaseSource bilinear() {
  CaseSource s;
  s.path = kBilinear;
  s.sets = {"output.plots=false"};
  return s;
}

// elasticity of (quantity, parameter) by method
std::map<std::string, double> by_method(const SensitivityTable& t, const std::string& q, const std::string& p) {
  std::map<std::string, double> out;
  for (const auto& r : t.rows)
    if (r.quantity == q && r.parameter == p) out[r.method] = r.elasticity;
  return out;
}

// "within 1%": relative to the larger elasticity, with a floor of 1e-3 for a negligible one.
void agree(double a, double b, const std::string& what) {
  BOOST_TEST_INFO(what << ": " << a << " against " << b);
  BOOST_CHECK_LE(std::abs(a - b), 0.01 * std::max(std::abs(a), std::abs(b)) + 1e-3);
}

}  // namespace

BOOST_AUTO_TEST_CASE(cvodes_and_differences_agree_on_the_point_path) {
  // Table 2 in tension with plasticity, rate-independent thresholds: the point path to 8% strain
  // crosses transformation onset, saturation and yield.
  CaseSource src = bilinear();
  src.sets = {"output.plots=false", "material.preset=\"niti-tension\"", "physics.plasticity=true",
              "material.E_M_MPa=9280.0", "material.k1_MPa=400.0", "material.Z1_MPa=10.0", "point.strain_max=0.08",
              "loading.values_MPa=[300.0]", "solver.backbone=\"driven\""};
  const io::LoadedCase lc = src.load();
  const std::vector<std::string> keys{"material.E_A_MPa", "material.E_M_MPa", "material.sigma_s0_tr_MPa",
                                      "material.sigma_f0_tr_MPa", "material.eps_m", "material.Z1_MPa",
                                      "material.sigma_y0_p_MPa"};
  const std::vector<double> strains{0.005, 0.02, 0.04, 0.065, 0.08};
  SensitivityOptions o;
  o.point_strains = strains;
  o.rod = "none";
  o.rel_step = 1e-3;
  const auto t = sensitivity(src, keys, o);
  int compared = 0;
  for (double e : strains)
    for (const auto& k : keys) {
      const auto m = by_method(t, "point_stress@" + std::to_string(e).substr(0, std::to_string(e).find_last_not_of('0') + 1), k);
      if (!m.count("cvodes") || !m.count("differences:point")) continue;
      agree(m.at("cvodes"), m.at("differences:point"), "point_stress@" + std::to_string(e) + " / " + k);
      ++compared;
    }
  BOOST_TEST(compared == static_cast<int>(strains.size() * keys.size()));
}

BOOST_AUTO_TEST_CASE(cvodes_differences_and_closed_form_agree_on_the_bilinear_scene) {
  // E_M = E_A, k1 = 0: the transformation tangent is E_t = E H / (E + H), H = (sigma_f - sigma_s)
  // / eps_m, and the transformation wave runs at sqrt(E_t / rho).
  const std::vector<std::string> keys{"material.sigma_s0_tr_MPa", "material.sigma_f0_tr_MPa", "material.eps_m",
                                      "rod.density_kg_m3"};
  SensitivityOptions o;
  o.rod = "reference";
  const auto t = sensitivity(bilinear(), keys, o);
  const double E = 53453.0, ss = 380.0, sf = 552.0, em = 0.044, H = (sf - ss) / em;
  const std::map<std::string, double> closed{
      {"material.sigma_s0_tr_MPa", -0.5 * E / (E + H) * ss / (sf - ss)},
      {"material.sigma_f0_tr_MPa", 0.5 * E / (E + H) * sf / (sf - ss)},
      {"material.eps_m", -0.5 * E / (E + H)},
      {"rod.density_kg_m3", -0.5}};
  for (const auto& k : keys) {
    const auto w = by_method(t, "speed:transformation", k);
    const auto c = by_method(t, "char_speed:transformation", k);
    BOOST_REQUIRE(w.count("cvodes") && w.count("differences:reference") && c.count("differences:backbone"));
    agree(w.at("cvodes"), closed.at(k), "speed:transformation cvodes / " + k);
    agree(w.at("differences:reference"), closed.at(k), "speed:transformation differences / " + k);
    agree(c.at("cvodes"), closed.at(k), "char_speed:transformation cvodes / " + k);
    agree(c.at("differences:backbone"), closed.at(k), "char_speed:transformation differences / " + k);
  }
  // Every quantity both ways.
  for (const char* q : {"speed:austenite_elastic", "plateau:austenite_elastic", "reflected_increment",
                        "speed:reflected_transformation", "plateau:reflected_transformation", "arrival@0.6"})
    for (const auto& k : keys) {
      const auto m = by_method(t, q, k);
      BOOST_REQUIRE(m.count("cvodes") && m.count("differences:reference"));
      agree(m.at("cvodes"), m.at("differences:reference"), std::string(q) + " / " + k);
    }
}

namespace {
const std::vector<std::string> kParams{"material.E_A_MPa", "material.sigma_f0_tr_MPa", "rod.density_kg_m3"};
const std::vector<double> kTrue{56000.0, 530.0, 6300.0};
const std::vector<std::string> kQuantities{"speed:austenite_elastic", "speed:transformation", "point_stress@0.005",
                                           "reflected_increment"};

Quantities truth() {
  CaseSource src = bilinear();
  for (std::size_t j = 0; j < kParams.size(); ++j) src.sets.push_back(override_of(kParams[j], kTrue[j]));
  QuantityOptions qo;
  qo.point_strains = {0.005};
  return reference_quantities(src.load().scene, qo);
}
}  // namespace

BOOST_AUTO_TEST_CASE(calibration_recovers_known_parameters) {
  const Quantities q = truth();
  std::vector<Target> targets;
  for (const auto& name : kQuantities) {
    const Quantity* x = find(q, name);
    BOOST_REQUIRE(x);
    targets.push_back(parse_target(name + "=" + std::to_string(x->value)));
  }
  const Fit f = calibrate::calibrate(bilinear(), kParams, targets, {});
  BOOST_TEST(f.met);
  for (std::size_t j = 0; j < kParams.size(); ++j) {
    BOOST_TEST_INFO(kParams[j] << " fitted " << f.params[j].fitted << " true " << kTrue[j]);
    BOOST_CHECK_LE(std::abs(f.params[j].fitted / kTrue[j] - 1.0), 1e-3);
  }
}

BOOST_AUTO_TEST_CASE(calibration_with_noise_lies_within_its_standard_errors) {
  const Quantities q = truth();
  const double z[] = {0.8, -1.1, 0.5, -0.3};  // fixed noise, in sigmas
  std::vector<Target> targets;
  for (std::size_t i = 0; i < kQuantities.size(); ++i) {
    const double v = find(q, kQuantities[i])->value, s = 0.005 * std::abs(v);
    targets.push_back(parse_target(kQuantities[i] + "=" + std::to_string(v + z[i] * s) + "+-" + std::to_string(s)));
  }
  const Fit f = calibrate::calibrate(bilinear(), kParams, targets, {});
  BOOST_TEST(f.met);
  for (std::size_t j = 0; j < kParams.size(); ++j) {
    BOOST_REQUIRE(f.params[j].stderr_.has_value());
    BOOST_TEST_INFO(kParams[j] << " fitted " << f.params[j].fitted << " +- " << *f.params[j].stderr_ << " true "
                               << kTrue[j]);
    BOOST_CHECK_LE(std::abs(f.params[j].fitted - kTrue[j]), 3.0 * *f.params[j].stderr_);
    BOOST_CHECK_GT(*f.params[j].stderr_, 0.0);
  }
  BOOST_TEST(std::abs(f.correlation[0][0] - 1.0) < 1e-12);
}

BOOST_AUTO_TEST_CASE(an_impossible_target_set_is_reported_as_such) {
  // Density alone scales every speed by the same factor: a ratio of 3200 / 300 cannot be met.
  const std::vector<Target> targets{parse_target("speed:austenite_elastic=3200"),
                                    parse_target("speed:transformation=300")};
  const Fit f = calibrate::calibrate(bilinear(), {"rod.density_kg_m3"}, targets, {});
  BOOST_TEST(!f.met);
  BOOST_TEST(f.verdict.find("cannot be met") != std::string::npos);
  int left = 0;
  for (const auto& r : f.residuals) left += r.met ? 0 : 1;
  BOOST_TEST(left >= 1);
}

BOOST_AUTO_TEST_CASE(the_fitted_case_runs_as_it_is) {
  const std::vector<Target> targets{parse_target("speed:austenite_elastic=3000"),
                                    parse_target("point_stress@0.005=280")};
  const Fit f = calibrate::calibrate(bilinear(), {"material.E_A_MPa", "rod.density_kg_m3:5000:8000"}, targets, {});
  BOOST_TEST(f.met);
  const auto dir = std::filesystem::temp_directory_path() / ("smawave_calibrate_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  write_calibration(dir.string(), f, bilinear(), false);
  const io::LoadedCase lc = io::load_case((dir / "fitted.toml").string());
  QuantityOptions qo;
  qo.point_strains = {0.005};
  const Quantities q = reference_quantities(lc.scene, qo);
  BOOST_TEST(std::abs(find(q, "speed:austenite_elastic")->value - f.residuals[0].fitted) < 1e-9 * 3000);
  BOOST_TEST(std::filesystem::exists(dir / "calibration.json"));
  BOOST_TEST(std::filesystem::exists(dir / "residuals.csv"));
  std::filesystem::remove_all(dir);
}

BOOST_AUTO_TEST_CASE(bad_specs_are_input_errors) {
  const io::LoadedCase lc = bilinear().load();
  BOOST_CHECK_THROW(parse_parameters({"material.E_A_MPA"}, lc), InputError);       // unknown key
  BOOST_CHECK_THROW(parse_parameters({"solver.rod"}, lc), InputError);             // not a number
  BOOST_CHECK_THROW(parse_parameters({"rod.density_kg_m3:7000:9000"}, lc), InputError);  // value outside
  BOOST_CHECK_THROW(parse_target("speed:austenite_elastic"), InputError);
  BOOST_CHECK_THROW(parse_target("speed:austenite_elastic=fast"), InputError);
  BOOST_CHECK_THROW(parse_target("speed:austenite_elastic=3000+-0"), InputError);
  BOOST_CHECK_THROW(calibrate::calibrate(bilinear(), {"rod.density_kg_m3"}, {parse_target("speed:plastic=800")}, {}), InputError);
  // The [calibration] table is checked at load.
  BOOST_CHECK_THROW(io::load_case(kBilinear, {"calibration.params=\"material.E_A\""}), InputError);
  BOOST_CHECK_THROW(io::load_case(kBilinear, {"calibration.targets=\"speed:plastic 800\""}), InputError);
  BOOST_CHECK_NO_THROW(io::load_case(kBilinear, {"calibration.params=\"material.E_A_MPa,rod.density_kg_m3:5000:8000\"",
                                                 "calibration.targets=\"speed:austenite_elastic=3000+-30; "
                                                 "point_stress@0.005=280\""}));
}
