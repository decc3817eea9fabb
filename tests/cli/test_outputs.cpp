#define BOOST_TEST_MODULE outputs
// The output conventions of docs/outputs.md, and every figure script run on a small run.
#include <boost/test/unit_test.hpp>

#include <nlohmann/json.hpp>

#include "cli_util.hpp"

namespace fs = std::filesystem;
using nlohmann::json;
using smawave::test::run_smawave;
using smawave::test::slurp;
using smawave::test::source;

namespace {

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// Every key of a JSON tree, for the unit-naming checks.
void keys_of(const json& j, std::vector<std::string>& out) {
  if (j.is_object())
    for (auto it = j.begin(); it != j.end(); ++it) {
      out.push_back(it.key());
      keys_of(it.value(), out);
    }
  else if (j.is_array())
    for (const auto& e : j) keys_of(e, out);
}

}  // namespace

BOOST_AUTO_TEST_CASE(a_rod_run_writes_integers_units_and_every_figure) {
  const fs::path tmp = smawave::test::fresh_dir("outputs_run");
  const auto r = run_smawave({"run", source("cases/fig10_three_wave.toml"), "--set", "rod.cells=100", "--out",
                              (tmp / "mpm").string()});
  BOOST_REQUIRE(r.exit_code == 0);
  for (const char* f : {"profiles.png", "xt.png", "gauges.png", "stats.csv", "summary.json", "manifest.json"})
    BOOST_TEST(fs::exists(tmp / "mpm" / f), f);
  const json s = json::parse(slurp(tmp / "mpm" / "summary.json"));
  BOOST_TEST(s["stats"]["steps"].is_number_integer());
  BOOST_TEST(s["stats"]["cells"].is_number_integer());
  BOOST_TEST(s["stats"]["wall_s"].is_number_float());
  std::vector<std::string> keys;
  keys_of(s, keys);
  for (const auto& k : keys) BOOST_TEST(!ends_with(k, "_J"), k << ": energies are per unit area, _J_per_m2");
  BOOST_TEST(s["energy"][0].contains("kinetic_J_per_m2"));
  BOOST_TEST(s["reference"].contains("exact"));
  const json manifest = json::parse(slurp(tmp / "mpm" / "manifest.json"));  // kept: the loop reads into it
  for (const auto& f : manifest["figures"]) BOOST_TEST(f["ok"].get<bool>());
  // The statistics are printed at the end, SUNDIALS' own table for MOL.
  BOOST_TEST(r.output.find("statistics") != std::string::npos);
  const auto m = run_smawave({"run", source("cases/fig10_three_wave.toml"), "--solver", "mol", "--set", "rod.cells=100",
                              "--set", "output.plots=false", "--out", (tmp / "mol").string()});
  BOOST_REQUIRE(m.exit_code == 0);
  BOOST_TEST(m.output.find("RHS fn evals") != std::string::npos, "the SUNDIALS statistics table");
  BOOST_TEST(fs::exists(tmp / "mol" / "sundials_stats.csv"));
  const auto q = run_smawave({"run", source("cases/fig10_three_wave.toml"), "--solver", "mol", "--set", "rod.cells=100",
                              "--set", "output.plots=false", "--quiet", "--out", (tmp / "q").string()});
  BOOST_TEST(q.output.find("RHS fn evals") == std::string::npos);
  fs::remove_all(tmp);
}

BOOST_AUTO_TEST_CASE(a_point_path_writes_time_in_ms_and_its_figure) {
  const fs::path tmp = smawave::test::fresh_dir("outputs_point");
  const auto r = run_smawave({"point", source("cases/fig08_backbone.toml"), "--out", (tmp / "p").string()});
  BOOST_REQUIRE(r.exit_code == 0);
  BOOST_TEST(slurp(tmp / "p" / "point.csv").rfind("time_ms,strain,stress_MPa", 0) == 0);
  BOOST_TEST(fs::exists(tmp / "p" / "stress_strain.png"));
  const json st = json::parse(slurp(tmp / "p" / "point_stats.json"));
  BOOST_TEST(st["calls"].is_number_integer());
  fs::remove_all(tmp);
}

BOOST_AUTO_TEST_CASE(the_study_and_validation_scripts_draw_every_figure) {
  const fs::path tmp = smawave::test::fresh_dir("outputs_scripts");
  const std::string py = fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  for (const char* kind : {"work-precision", "stability"}) {
    const fs::path d = tmp / kind;
    fs::create_directories(d);
    const bool wp = std::string(kind) == "work-precision";
    fs::copy_file(source(wp ? "docs/perf/study/wp_fig10/work_precision.csv" : "docs/perf/study/stab_stiff/stability.csv"),
                  d / (wp ? "work_precision.csv" : "stability.csv"));
    const auto r = smawave::io::run_process({py, source("scripts/plot_study.py"), d.string(), kind}, 300.0);
    BOOST_TEST(r.ok(), r.output);
    for (const char* f : wp ? std::vector<const char*>{"work_precision_rod.png", "cost_vs_size.png", "fastest.md"}
                            : std::vector<const char*>{"stability_overview.png"})
      BOOST_TEST(fs::exists(d / f), f);
  }
  // The validation figures on the CI suite.
  const auto v = run_smawave({"validate", source("validation/suite_ci.toml"), "--strict-plots", "--out",
                              (tmp / "val").string()},
                             600.0);
  BOOST_TEST(v.exit_code == 0, v.errors);
  for (const char* f : {"verify_elastic_xt.png", "fig12_xt.png", "errors.csv", "report.md"})  // the CI suite has no paper figure
    BOOST_TEST(fs::exists(tmp / "val" / f), f);
  fs::remove_all(tmp);
}
