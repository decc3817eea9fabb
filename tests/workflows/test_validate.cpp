#define BOOST_TEST_MODULE validate
// The validation suite: suite files are checked like case files; the error table's bands pass
// and fail where they should on synthetic results; and the reduced suite (validation/
// suite_ci.toml: the scenes where the reference is exact, coarse) meets the bands:
// MPM and MOL wave speeds within 2% of the reference, reflected increments within 3%, and the
// two measuring methods (front tracking, gauge cross-correlation) within 2% of each other.
// A solver that is not built is skipped with a message; a solver that fails is a failure.
#include <boost/test/unit_test.hpp>

#include <filesystem>
#include <set>
#include <tuple>
#include <fstream>
#include <sstream>
#include <unistd.h>

#include "smawave/core/error.hpp"
#include "smawave/workflows/validate.hpp"

using namespace smawave;
namespace fs = std::filesystem;

namespace {

fs::path tmpdir(const std::string& name) {
  fs::path d = fs::temp_directory_path() / ("smawave_test_validate_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

fs::path write(const fs::path& dir, const std::string& name, const std::string& text) {
  std::ofstream(dir / name) << text;
  return dir / name;
}

const std::string kScene = std::string("[[scene]]\nname = \"e\"\ncase = \"") + SMAWAVE_SOURCE_DIR +
                           "/cases/verify_elastic.toml\"\nexact = true\n";

void expect_error(const std::string& text, const std::string& key, const std::string& needle) {
  const auto dir = tmpdir("bad");
  const auto file = write(dir, "suite.toml", text);
  try {
    workflows::load_suite(file.string());
    BOOST_ERROR("no error for " << key);
  } catch (const InputError& e) {
    BOOST_TEST(e.key() == key, "key " << e.key() << " in: " << e.what());
    BOOST_TEST(std::string(e.what()).find(needle) != std::string::npos, e.what());
  }
  fs::remove_all(dir);
}

Wave wave(const std::string& kind, double speed, double ahead, double behind) {
  Wave w;
  w.kind = kind;
  w.speed = speed;
  w.stress_ahead = ahead;
  w.stress_behind = behind;
  w.born_x = 1.0;
  return w;
}

workflows::JobResult job(const std::string& solver, double speed, double increment) {
  workflows::JobResult j;
  j.scene = "e";
  j.solver = solver;
  j.status = "ok";
  j.result.xt.x = {0.0, 1.0};
  j.result.xt.t = {0.0, 1e-4};
  j.result.xt.stress = {0.0, 100e6, 0.0, 100e6};
  j.measured.waves = {wave("austenite_elastic", speed, 0, 100e6)};
  j.measured.reflection.present = true;
  j.measured.reflection.incident = 100e6;
  j.measured.reflection.reflected_increment = increment;
  GaugeSpeed g;
  g.ok = true;
  g.speed = speed * 1.01;
  j.measured.xcorr = {g};
  j.measured.window_speed = {speed};  // what analysis::measure finds: no track on a 2-point field
  return j;
}

const workflows::ErrorRow* row(const std::vector<workflows::ErrorRow>& rows, const std::string& quantity) {
  for (const auto& r : rows)
    if (r.quantity == quantity) return &r;
  return nullptr;
}

}  // namespace

BOOST_AUTO_TEST_CASE(bad_suites_are_input_errors) {
  expect_error("titel = \"x\"\n" + kScene, "titel", "did you mean \"title\"");
  expect_error("solvers = [\"fem\"]\n" + kScene, "solvers", "unknown rod solver");
  expect_error("title = \"x\"\n", "scene", "no [[scene]]");
  expect_error("[[scene]]\nname = \"a\"\ncase = \"no/such/case.toml\"\n", "scene.a.case", "no such case file");
  expect_error(kScene + kScene, "scene.e.name", "two scenes");
  expect_error(kScene + "[tolerance]\nexact_speed = 2.0\n", "tolerance.exact_speed", "must be in (0, 1)");
  expect_error(kScene + "[[figure]]\nname = \"f\"\nscenes = [\"nope\"]\n", "figure.f.scenes", "no such scene");
  expect_error(kScene + "[[ratio]]\nquantity = \"q\"\nnumerator = {scene = \"e\", wave = \"w\"}\n", "ratio.denominator",
               "missing required table");
}

BOOST_AUTO_TEST_CASE(bands_on_synthetic_results) {
  const auto dir = tmpdir("synthetic");
  const auto suite = workflows::load_suite(write(dir, "suite.toml", kScene).string());
  BOOST_TEST(suite.solvers.size() == 3u);
  // Exact scene: mpm 1.9% off passes, mol 2.1% off fails; reflection mpm 2.9% passes.
  std::vector<workflows::JobResult> jobs = {job("reference", 1000, 100e6), job("mpm", 1019, 102.9e6), job("mol", 979, 100e6)};
  auto rows = workflows::build_rows(suite, jobs, workflows::compare_jobs(suite, jobs), false);
  const auto* sp = row(rows, "speed austenite_elastic");
  BOOST_REQUIRE(sp);
  BOOST_TEST(*sp->reference == 1000.0);
  BOOST_TEST(*sp->mpm_rel == 0.019, boost::test_tools::tolerance(1e-9));
  BOOST_TEST(*sp->mol_rel == -0.021, boost::test_tools::tolerance(1e-9));
  BOOST_REQUIRE(sp->pass);
  BOOST_TEST(!*sp->pass);
  BOOST_TEST(sp->note.find("mol off by -2.10%") != std::string::npos, sp->note);
  const auto* re = row(rows, "reflected increment");
  BOOST_REQUIRE(re);
  BOOST_TEST(*re->pass);
  // Methods: cross-correlation 1% above the fronts for every solver: passes.
  const auto* me = row(rows, "speed austenite_elastic (xcorr vs fronts)");
  BOOST_REQUIRE(me);
  BOOST_TEST(me->rel_to == "fronts");
  BOOST_TEST(*me->mpm_rel == 0.01, boost::test_tools::tolerance(1e-9));
  BOOST_TEST(*me->pass);
  // A failed solver fails the band and says so.
  jobs[2].status = "failed";
  jobs[2].message = "ARK_CONV_FAILURE";
  rows = workflows::build_rows(suite, jobs, workflows::compare_jobs(suite, jobs), false);
  sp = row(rows, "speed austenite_elastic");
  BOOST_TEST(!*sp->pass);
  BOOST_TEST(sp->note.find("mol failed") != std::string::npos, sp->note);
  // The files: header columns of errors.csv.
  workflows::write_errors_csv(dir / "errors.csv", rows);
  std::ifstream in(dir / "errors.csv");
  std::string head;
  std::getline(in, head);
  BOOST_TEST(head.rfind("scene,quantity,unit,reference,mpm,mpm_rel_error,mol,mol_rel_error,paper,bekker,band,pass", 0) == 0);
  fs::remove_all(dir);
}

BOOST_AUTO_TEST_CASE(wave_matching) {
  const std::vector<Wave> measured = {wave("austenite_elastic", 2900, 0, 381e6), wave("transformation", 700, 381e6, 500e6),
                                      wave("reflected_austenite_elastic", 2900, 381e6, 760e6)};
  std::vector<bool> used(measured.size(), false);
  BOOST_TEST(analysis::match_wave(wave("transformation", 750, 380e6, 500e6), measured, used, 500e6, 1.0, 3e-4) == 1);
  BOOST_TEST(analysis::match_wave(wave("austenite_elastic", 2878, 0, 380e6), measured, used, 500e6, 1.0, 3e-4) == 0);
  // Taken waves are not matched twice; levels far off are not matched at all.
  BOOST_TEST(analysis::match_wave(wave("austenite_elastic", 2878, 0, 380e6), measured, used, 500e6, 1.0, 3e-4) == -1);
  BOOST_TEST(analysis::match_wave(wave("plastic", 800, 700e6, 1000e6), measured, used, 500e6, 1.0, 3e-4) == -1);
}

BOOST_AUTO_TEST_CASE(reduced_suite_meets_the_bands) {
  const auto suite = workflows::load_suite(std::string(SMAWAVE_SOURCE_DIR) + "/validation/suite_ci.toml");
  const auto dir = tmpdir("ci");
  workflows::ValidationReport rep;
  {
    io::OutputStage stage(dir / "out");
    workflows::ValidateOptions opt;
    opt.jobs = 2;
    opt.plots = false;
    opt.term = nullptr;
    rep = workflows::run_validation(suite, opt, stage);
    stage.commit();
  }
  for (const char* f : {"errors.csv", "report.md", "report.tex", "suite.json"})
    BOOST_TEST(fs::exists(dir / "out" / f), f);
  std::set<std::string> skip;
  std::set<std::pair<std::string, std::string>> ran;  // (scene, solver) jobs of the suite
  for (const auto& j : rep.jobs) {
    ran.insert({j.scene, j.solver});
    if (j.status == "unavailable") {
      BOOST_TEST_MESSAGE("skipping " << j.solver << " on " << j.scene << ": not built (" << j.message << ")");
      skip.insert(j.solver);
    } else {
      BOOST_TEST(j.status == "ok", j.scene << "/" << j.solver << ": " << j.message);
    }
  }
  int speed_rows = 0, method_rows = 0, reflection_rows = 0;
  for (const auto& r : rep.rows) {
    const std::string where = r.scene + " " + r.quantity + ": " + r.note;
    if (r.rel_to == "fronts") {
      // The two measuring methods, every solver that measured both.
      for (const auto& [name, e] : {std::pair{"reference", r.reference_rel}, {"mpm", r.mpm_rel}, {"mol", r.mol_rel}}) {
        if (skip.count(name) || !ran.count({r.scene, name}) || !e) continue;
        // A fan of the exact reference has no single speed for two methods to agree on.
        if (std::string(name) == "reference" && r.note.find("reference: a fan") != std::string::npos) continue;
        ++method_rows;
        BOOST_TEST(std::abs(*e) <= suite.tol.methods, name << " xcorr vs fronts " << *e << " at " << where);
      }
      continue;
    }
    const bool reflection = r.quantity == "reflected increment";
    const bool speed = r.quantity.rfind("speed ", 0) == 0;
    if (!reflection && !speed) continue;
    const double tol = reflection ? suite.tol.exact_reflection : suite.tol.exact_speed;
    (reflection ? reflection_rows : speed_rows)++;
    BOOST_TEST_REQUIRE(r.reference.has_value(), where);
    for (const auto& [name, v, e] : {std::tuple{"mpm", r.mpm, r.mpm_rel}, {"mol", r.mol, r.mol_rel}}) {
      if (skip.count(name) || !ran.count({r.scene, name})) continue;
      BOOST_TEST(v.has_value(), name << " did not measure " << where);
      if (e) BOOST_TEST(std::abs(*e) <= tol, name << " off by " << 100 * *e << "% at " << where);
    }
  }
  BOOST_TEST(speed_rows >= 8);
  BOOST_TEST(reflection_rows >= 2);
  BOOST_TEST(method_rows >= 8);
  fs::remove_all(dir);
}
