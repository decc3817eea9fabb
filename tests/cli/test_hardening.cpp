#define BOOST_TEST_MODULE hardening
// What no case file or path may do (issue [hardening]): run a command, write a NaN, mix old and
// new outputs or delete what smawave did not write; figures that fail are warnings, or errors
// with --strict-plots.
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cli_util.hpp"
#include "smawave/core/error.hpp"
#include "smawave/io/output.hpp"

namespace fs = std::filesystem;
using smawave::test::run_smawave;
using smawave::test::source;

namespace {

using smawave::test::slurp;

// Every file below dir whose name is `name`.
std::vector<fs::path> find_named(const fs::path& dir, const std::string& name) {
  std::vector<fs::path> out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.path().filename() == name) out.push_back(e.path());
  return out;
}

}  // namespace

BOOST_AUTO_TEST_CASE(names_with_shell_syntax_run_nothing) {
  const fs::path tmp = smawave::test::fresh_dir("inject");
  const std::string evil = "x';touch INJECTED;'$(touch INJECTED2) `touch INJECTED3` \"q\"";
  const fs::path case_file = tmp / (evil + ".toml");
  fs::copy_file(source("cases/fig12_elastic_reflection.toml"), case_file);
  const fs::path out = tmp / ("out " + evil);
  const auto r = run_smawave({"run", case_file.string(), "--solver", "reference", "--out", out.string()});
  BOOST_TEST(r.exit_code == 0, r.errors);
  BOOST_TEST(fs::exists(out / "profiles.png"), "the figures were made");
  BOOST_TEST(fs::exists(out / "xt.png"));
  for (const char* f : {"INJECTED", "INJECTED2", "INJECTED3"}) {
    BOOST_TEST(find_named(tmp, f).empty(), f << " was created under the temp folder");
    BOOST_TEST(!fs::exists(fs::current_path() / f), f << " was created in the working folder");
  }
  const auto m = nlohmann::json::parse(slurp(out / "manifest.json"));
  BOOST_TEST(m["figures"].size() == 1u);
  BOOST_TEST(m["figures"][0]["ok"].get<bool>());
  fs::remove_all(tmp);
}

BOOST_AUTO_TEST_CASE(an_earlier_output_is_replaced_whole_and_a_foreign_folder_is_kept) {
  const fs::path tmp = smawave::test::fresh_dir("housekeeping");
  const std::string fig12 = source("cases/fig12_elastic_reflection.toml");
  const fs::path out = tmp / "out";
  auto run = [&](std::vector<std::string> extra) {
    std::vector<std::string> a{"run", fig12, "--solver", "reference", "--set", "output.plots=false", "--out",
                               out.string()};
    a.insert(a.end(), extra.begin(), extra.end());
    return run_smawave(a);
  };
  BOOST_REQUIRE(run({}).exit_code == 0);
  std::ofstream(out / "old_point.csv") << "left from an earlier run\n";
  BOOST_TEST(run({}).exit_code == 0);
  BOOST_TEST(!fs::exists(out / "old_point.csv"), "old and new files mixed");
  BOOST_TEST(fs::exists(out / "profiles.csv"));
  BOOST_TEST(smawave::test::leftovers(tmp).empty());

  // A folder smawave did not write: refused, untouched; with --force our files are added.
  const fs::path foreign = tmp / "mine";
  fs::create_directories(foreign);
  std::ofstream(foreign / "thesis.tex") << "do not delete\n";
  auto r = run_smawave({"run", fig12, "--solver", "reference", "--set", "output.plots=false", "--out", foreign.string()});
  BOOST_TEST(r.exit_code == 2);
  BOOST_TEST(r.errors.find("--force") != std::string::npos, r.errors);
  BOOST_TEST(!fs::exists(foreign / "profiles.csv"));
  r = run_smawave({"run", fig12, "--solver", "reference", "--set", "output.plots=false", "--out", foreign.string(),
               "--force"});
  BOOST_TEST(r.exit_code == 0, r.errors);
  BOOST_TEST(fs::exists(foreign / "thesis.tex"));
  BOOST_TEST(fs::exists(foreign / "profiles.csv"));

  // An --out that is a regular file, and an empty --out, are refused before any solve.
  std::ofstream(tmp / "file") << "x\n";
  r = run_smawave({"run", fig12, "--solver", "reference", "--out", (tmp / "file").string()});
  BOOST_TEST(r.exit_code == 2);
  BOOST_TEST(r.errors.find("is an existing file") != std::string::npos, r.errors);
  BOOST_TEST(slurp(tmp / "file") == "x\n");
  r = run_smawave({"run", fig12, "--solver", "reference", "--out", ""});
  BOOST_TEST(r.exit_code == 2);
  BOOST_TEST(r.errors.find("--out") != std::string::npos, r.errors);
  fs::remove_all(tmp);
}

BOOST_AUTO_TEST_CASE(a_failed_figure_is_a_warning_or_with_strict_plots_an_error) {
  const fs::path tmp = smawave::test::fresh_dir("figures");
  const std::string fig12 = source("cases/fig12_elastic_reflection.toml");
  ::setenv("SMAWAVE_PYTHON", "/bin/false", 1);
  auto r = run_smawave({"run", fig12, "--solver", "reference", "--out", (tmp / "a").string()});
  BOOST_TEST(r.exit_code == 0);
  BOOST_TEST(r.errors.find("warning: plotting failed (plot_run.py)") != std::string::npos, r.errors);
  const auto m = nlohmann::json::parse(slurp(tmp / "a" / "manifest.json"));
  BOOST_TEST(!m["figures"][0]["ok"].get<bool>());
  r = run_smawave({"run", fig12, "--solver", "reference", "--out", (tmp / "b").string(), "--strict-plots"});
  ::unsetenv("SMAWAVE_PYTHON");
  BOOST_TEST(r.exit_code == 6);
  BOOST_TEST(!fs::exists(tmp / "b"));
  BOOST_TEST(smawave::test::leftovers(tmp).empty());
  fs::remove_all(tmp);
}

BOOST_AUTO_TEST_CASE(a_non_finite_number_is_a_solver_failure) {
  BOOST_CHECK_THROW(smawave::io::finite(std::nan(""), "x"), smawave::SolverError);
  BOOST_CHECK_THROW(smawave::io::finite(HUGE_VAL, "x"), smawave::SolverError);
  BOOST_TEST(smawave::io::finite(1.5, "x") == 1.5);
  const fs::path tmp = smawave::test::fresh_dir("nonfinite");
  nlohmann::json j{{"ok", 1.0}, {"deep", {{"list", {1.0, std::nan("")}}}}};
  try {
    smawave::io::write_json_file(tmp / "x.json", j);
    BOOST_ERROR("no error");
  } catch (const smawave::SolverError& e) {
    BOOST_TEST(std::string(e.what()).find("x.json.deep.list[1] is NaN") != std::string::npos, e.what());
  }
  BOOST_TEST(!fs::exists(tmp / "x.json"));
  fs::remove_all(tmp);
}

BOOST_AUTO_TEST_CASE(an_unresolved_speed_is_marked_not_reported) {
  // 50 cells: the transformation front of Fig. 10 travels too few cells to be timed.
  const fs::path tmp = smawave::test::fresh_dir("unresolved");
  const auto r = run_smawave({"run", source("cases/fig10_three_wave.toml"), "--set", "rod.cells=50", "--set",
                          "output.plots=false", "--out", (tmp / "o").string()});
  BOOST_REQUIRE(r.exit_code == 0);
  const auto j = nlohmann::json::parse(slurp(tmp / "o" / "summary.json"));
  int unresolved = 0;
  for (const auto& w : j["waves"]) {
    const double v = w["speed_m_per_s"].get<double>();
    if (!w["resolved"].get<bool>()) {
      ++unresolved;
      BOOST_TEST(!w["unresolved_reason"].get<std::string>().empty());
    } else {
      BOOST_TEST(v <= 2879.0 * 1.05 * 1.001);  // no resolved speed above the bar speed
    }
  }
  BOOST_TEST(unresolved > 0);
  BOOST_TEST(r.output.find("UNRESOLVED") != std::string::npos);
  fs::remove_all(tmp);
}
