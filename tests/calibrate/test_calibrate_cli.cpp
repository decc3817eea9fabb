// smawave sensitivity / calibrate from the command line: exit status and what is written.
#define BOOST_TEST_MODULE calibrate_cli
#include <boost/test/unit_test.hpp>

#include <filesystem>
#include <string>

#include "../cli/cli_util.hpp"

namespace fs = std::filesystem;
using namespace smawave::test;

BOOST_AUTO_TEST_CASE(targets_that_cannot_be_met_exit_7_with_the_fit_written) {
  const fs::path out = fresh_dir("cal_cli") / "fit";
  const auto r = run_smawave({"calibrate", source("cases/verify_bilinear_soft.toml"), "--params", "rod.density_kg_m3",
                              "--target", "speed:austenite_elastic=3200", "--target", "speed:transformation=300",
                              "--set", "output.plots=false", "--out", out.string(), "-q"});
  BOOST_TEST(r.exit_code == 7, r.output);
  BOOST_TEST(r.output.find("cannot be met") != std::string::npos, r.output);
  for (const char* f : {"calibration.json", "residuals.csv", "fitted.toml", "manifest.json"})
    BOOST_TEST(fs::exists(out / f), f);
  // The fitted case runs as it is.
  const auto run = run_smawave({"run", (out / "fitted.toml").string(), "--solver", "reference", "--set",
                                "output.plots=false", "--out", (out.parent_path() / "run").string(), "-q"});
  BOOST_TEST(run.exit_code == 0, run.errors);
  fs::remove_all(out.parent_path());
}

BOOST_AUTO_TEST_CASE(bad_parameters_and_targets_exit_2_and_write_nothing) {
  const fs::path out = fresh_dir("cal_cli_bad") / "x";
  const std::string c = source("cases/verify_bilinear_soft.toml");
  for (const auto& args : std::vector<std::vector<std::string>>{
           {"calibrate", c, "--params", "material.E_A", "--target", "speed:austenite_elastic=3000"},
           {"calibrate", c, "--params", "material.E_A_MPa", "--target", "speed:austenite_elastic"},
           {"calibrate", c, "--params", "material.E_A_MPa", "--target", "speed:plastic=800"},
           {"sensitivity", c, "--params", "solver.rod"}}) {
    auto a = args;
    a.insert(a.end(), {"--out", out.string()});
    const auto r = run_smawave(a);
    BOOST_TEST(r.exit_code == 2, r.errors);
    BOOST_TEST(count_lines(r.errors) == 1, r.errors);
    BOOST_TEST(!fs::exists(out));
  }
  fs::remove_all(out.parent_path());
}

BOOST_AUTO_TEST_CASE(sensitivity_writes_its_table) {
  const fs::path out = fresh_dir("cal_cli_sens") / "s";
  const auto r = run_smawave({"sensitivity", source("cases/verify_bilinear_soft.toml"), "--params",
                              "material.sigma_f0_tr_MPa,rod.density_kg_m3", "--rod", "none", "--set",
                              "output.plots=false", "--out", out.string(), "-q"});
  BOOST_TEST(r.exit_code == 0, r.output);
  const std::string csv = slurp(out / "sensitivity.csv");
  BOOST_TEST(csv.rfind("quantity,unit,parameter,parameter_unit,parameter_value,value,derivative,elasticity,method\n", 0) == 0);
  BOOST_TEST(csv.find("speed:transformation,m/s,rod.density_kg_m3") != std::string::npos);
  fs::remove_all(out.parent_path());
}
