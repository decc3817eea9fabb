#define BOOST_TEST_MODULE study
// The studies of issue [study] at tiny settings: the work-precision CSV holds every point
// integrator ([model]) and every MOL integrator ([mol]) with measured errors, and the stability
// study classifies an explicit integrator as failed or inaccurate on the stiff scene while the
// implicit return map stays ok; a generated setting that is bad input is a result, not a crash.
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include <boost/test/unit_test.hpp>

#include "smawave/core/error.hpp"
#include "smawave/io/case.hpp"
#include "smawave/io/output.hpp"
#include "smawave/workflows/study.hpp"
#include "smawave/point/integrator.hpp"
#include "smawave/rod/mol.hpp"

using namespace smawave;
namespace fs = std::filesystem;

namespace {

std::string case_path(const std::string& stem) { return std::string(SMAWAVE_SOURCE_DIR) + "/cases/" + stem + ".toml"; }

fs::path temp_out(const std::string& name) {
  return fs::temp_directory_path() / ("smawave_test_study_" + std::to_string(::getpid())) / name;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

workflows::StudyOptions tiny() {
  workflows::StudyOptions o;
  o.jobs = 2;
  o.progress = false;
  o.plots = false;
  o.point_strain_max = 0.02;  // past the transformation start (strain ~0.007), 20 us at 1000 1/s
  o.repeats = 1;
  return o;
}

// The point level of the stability study swept over fixed steps only (no stiffness or
// tolerance sweep), for `methods`.
workflows::StudyOptions point_step_sweep(std::vector<std::string> methods, std::vector<double> steps) {
  auto o = tiny();
  o.level = "point";
  o.point_methods = std::move(methods);
  o.stab_steps = std::move(steps);
  o.stab_z_scales = std::vector<double>{};
  o.stab_n = std::vector<double>{};
  o.stab_tolerances = std::vector<double>{};
  return o;
}

}  // namespace

BOOST_AUTO_TEST_CASE(work_precision_csv_holds_every_method) {
  // Elastic rod (the exact reference applies), 20 cells, to 0.1 ms (the front passes 0.75 m at 0.07 ms).
  const auto lc = io::load_case(case_path("verify_elastic"), {"rod.cells=20", "output.end_time_ms=0.1",
                                                              "output.gauges_m=[0.75, 0.5]",
                                                              "output.profile_times_ms=[0.1]"});
  auto o = tiny();
  o.tolerances = std::vector<double>{1e-4};
  o.macro_steps = std::vector<double>{2e-7};
  o.rod_tolerances = std::vector<double>{1e-4};
  o.rod_cells = std::vector<int>{20};
  o.base_cells = 20;
  o.base_rtol = 1e-4;
  io::OutputStage stage(temp_out("wp"));
  std::vector<std::string> notes;
  const auto rows = workflows::study_work_precision(lc, o, stage, notes);

  const fs::path csv = stage.file("work_precision.csv");
  BOOST_REQUIRE(fs::exists(csv));
  const std::string text = slurp(csv);
  BOOST_TEST(text.find("nan") == std::string::npos);
  BOOST_TEST(text.rfind("level,problem,solver,method,sweep,setting,tolerance,dt_s,cells,outcome,error", 0) == 0);

  std::set<std::string> point_methods, mol_methods, mpm_methods;
  for (const auto& r : rows) {
    (r.solver == "point" ? point_methods : r.solver == "mol" ? mol_methods : mpm_methods).insert(r.method);
    BOOST_TEST_CONTEXT(r.solver << " " << r.method << " " << r.setting << ": " << r.message) {
      BOOST_TEST(!r.failed);
      BOOST_TEST(std::isfinite(r.error));
      BOOST_TEST(r.cpu_s > 0.0);
      BOOST_TEST(text.find("," + r.method + ",") != std::string::npos);
    }
  }
  for (const auto& m : point_integrator_names()) {
    BOOST_TEST(point_methods.count(m) == 1u, "point level lacks " << m);
    BOOST_TEST(mpm_methods.count(m) == 1u, "MPM rod level lacks " << m);
  }
  for (const auto& m : mol_integrator_names()) BOOST_TEST(mol_methods.count(m) == 1u, "MOL rod level lacks " << m);
  // Beside the five integrators: each batchable adaptive one batched and per point on the
  // multi-point problem, and arkode-dirk with the two cheap ESDIRK tables, on the path and batched.
  std::size_t variants = 0;
  for (const auto& e : point_integrators()) variants += 1 + (e.traits.batchable && e.traits.adaptive ? 2 : 0);
  BOOST_TEST(point_methods.size() == variants + 4u);
  BOOST_TEST(point_methods.count("arkode-dirk ESDIRK325L2SA_5_2_3 (batched)") == 1u);
  BOOST_TEST(point_methods.count("arkode-dirk ESDIRK325L2SA_5_2_3") == 1u);
  BOOST_TEST(point_methods.count("arkode-dirk ESDIRK324L2SA_4_2_3") == 1u);
  BOOST_TEST(mol_methods.size() == mol_integrator_names().size());

  // Two points of physics: at rtol 1e-4 the adaptive point integrators are within 1e-3 of the
  // converged path; the 20-cell MOL rod of an elastic scene is within 20 % of the exact solution.
  for (const auto& r : rows) {
    if (r.level == "point" && r.sweep == "tolerance") BOOST_TEST(r.error < 1e-3, r.method);
    if (r.solver == "mol") BOOST_TEST(r.error < 0.2, r.method << " " << r.error);
    if (r.level == "rod") BOOST_TEST(r.reference.find("exact") != std::string::npos);
  }
}

// Issue [point-speed]: the point level compares the batched path with the per-point path on the
// same 8-point problem (strain rates +-20 % around each path's), each point against its own
// converged path: the rows exist for every batchable integrator on Fig. 8 and Fig. 16, and the
// batched error is finite and within a factor of 10 of the per-point error at the same tolerance.
BOOST_AUTO_TEST_CASE(point_level_compares_batched_with_per_point) {
  const auto lc = io::load_case(case_path("fig08_backbone"));
  auto o = tiny();
  o.level = "point";
  o.tolerances = std::vector<double>{1e-6};
  o.point_methods = {"arkode-dirk", "arkode-erk", "cvode-bdf"};
  io::OutputStage stage(temp_out("wp_batch"));
  std::vector<std::string> notes;
  const auto rows = workflows::study_work_precision(lc, o, stage, notes);
  BOOST_TEST(notes.empty());
  int pairs = 0;
  for (const auto& e : point_integrators()) {
    if (!e.traits.batchable) continue;
    for (const std::string prob : {"fig08_backbone", "fig16_rate_3000"}) {
      const workflows::WorkPrecisionRow *b = nullptr, *p = nullptr;
      for (const auto& r : rows)
        if (r.problem == prob && r.setting == "rtol=1e-06") {
          if (r.method == std::string(e.name) + " (batched)") b = &r;
          if (r.method == std::string(e.name) + " (per point)") p = &r;
        }
      BOOST_TEST_CONTEXT(e.name << " on " << prob) {
        BOOST_REQUIRE(b != nullptr);
        BOOST_REQUIRE(p != nullptr);
        BOOST_TEST(!b->failed, b->message);
        BOOST_TEST(!p->failed, p->message);
        BOOST_TEST(std::isfinite(b->error));
        BOOST_TEST(std::isfinite(p->error));
        BOOST_TEST(b->error > 0.0);
        BOOST_TEST(b->error <= 10.0 * p->error, b->error << " against " << p->error);
        BOOST_TEST(b->updates == p->updates);  // the same 8 points, the same macro steps
        BOOST_TEST(b->reference.find("8 points") != std::string::npos, b->reference);
        ++pairs;
      }
    }
  }
  BOOST_TEST(pairs == 6);
}

BOOST_AUTO_TEST_CASE(explicit_integrator_fails_on_stiff_scene) {
  // Z1, Z2 100 times smaller than Table 2: E dlambda/dF ~ 1.6e9 1/s, so one explicit step of
  // 0.1 us has h lambda ~ 160, far outside any explicit stability region.
  const auto lc = io::load_case(case_path("stiff_mol"));
  const auto o = point_step_sweep({"arkode-erk", "return-map"}, {1e-7, 1e-3});  // 1 ms is longer than the path: bad input
  io::OutputStage stage(temp_out("stab"));
  std::vector<std::string> notes;
  const auto rows = workflows::study_stability(lc, o, stage, notes);
  BOOST_REQUIRE(fs::exists(stage.file("stability.csv")));
  const std::string text = slurp(stage.file("stability.csv"));
  BOOST_TEST(text.find("arkode-erk") != std::string::npos);
  BOOST_TEST(text.find("nan") == std::string::npos);

  int seen = 0;
  for (const auto& r : rows) {
    BOOST_TEST_CONTEXT(r.method << " " << r.parameter << "=" << r.value << ": " << r.outcome << " " << r.message) {
      BOOST_TEST(r.parameter == "dt_us");
      BOOST_TEST(!r.message.empty());
      if (r.value > 100.0) {  // the generated step longer than the path: a failed result
        BOOST_TEST(r.outcome == "failed");
        BOOST_TEST(r.message.find("input") != std::string::npos);
      } else if (r.method == "arkode-erk") {
        BOOST_TEST((r.outcome == "failed" || r.outcome == "inaccurate"));
        ++seen;
      } else {
        BOOST_TEST(r.outcome == "ok");  // backward Euler is stable at any step
        ++seen;
      }
    }
  }
  BOOST_TEST(seen == 2);
  BOOST_TEST(rows.size() == 4u);
}

BOOST_AUTO_TEST_CASE(fixed_step_arkode_dirk_is_rescued_on_stiff_scene) {
  // Issue [point-speed]: fixed-step arkode-dirk failed at every step on this scene
  // (ARK_CONV_FAILURE: a fixed step cannot shrink after SUNDIALS' Newton fails at the flow onset);
  // a failed call is now retried with the globalised stage solver (the return map's solution as
  // Newton's start) and then with halved steps, so the return map's ok cells are ok or inaccurate.
  const auto lc = io::load_case(case_path("stiff_mol"));
  const auto o = point_step_sweep({"arkode-dirk"}, {1e-7, 1e-6});
  io::OutputStage stage(temp_out("stab_dirk"));
  std::vector<std::string> notes;
  const auto rows = workflows::study_stability(lc, o, stage, notes);
  BOOST_TEST(rows.size() == 2u);
  for (const auto& r : rows)
    BOOST_TEST_CONTEXT(r.method << " " << r.parameter << "=" << r.value << ": " << r.outcome << " " << r.message) {
      BOOST_TEST((r.outcome == "ok" || r.outcome == "inaccurate"));
    }
}

// A study's own setting that is bad input for a scene (MOL with 1 cell) is refused while the
// study plans, as the case load would refuse it: an InputError naming the case, the study and
// the key, before any run (it was an InternalError of the MOL rod inside the run).
BOOST_AUTO_TEST_CASE(bad_study_cells_are_input_errors) {
  const auto lc = io::load_case(case_path("verify_elastic"),
                                {"rod.cells=20", "output.end_time_ms=0.1", "output.profile_times_ms=[0.1]"});
  auto o = tiny();
  o.level = "rod";
  o.rod_tolerances = std::vector<double>{1e-4};
  o.rod_cells = std::vector<int>{1};
  o.base_cells = 20;
  io::OutputStage stage(temp_out("bad_cells"));
  std::vector<std::string> notes;
  try {
    workflows::study_work_precision(lc, o, stage, notes);
    BOOST_ERROR("no error for a MOL study at 1 cell");
  } catch (const InputError& e) {
    BOOST_TEST(e.key() == "rod.cells");
    BOOST_TEST(std::string(e.what()).find("verify_elastic.toml (study)") != std::string::npos, e.what());
    BOOST_TEST(std::string(e.what()).find("at least 2 cells") != std::string::npos, e.what());
  }
  BOOST_TEST(!fs::exists(stage.file("work_precision.csv")));
}
