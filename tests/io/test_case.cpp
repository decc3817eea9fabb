#define BOOST_TEST_MODULE io
// Case files: every kind of bad input gets an InputError naming file, key, value and reason.
#include <boost/test/data/test_case.hpp>
#include <boost/test/unit_test.hpp>

#include "smawave/core/error.hpp"
#include "smawave/io/case.hpp"
#include "smawave/io/output.hpp"
#include "smawave/rod/run.hpp"

#include <filesystem>
#include <functional>
#include <fstream>
#include <sys/wait.h>
#include <unistd.h>

using namespace smawave;
namespace bdata = boost::unit_test::data;

namespace {

const std::string base = R"(
[material]
preset = "niti-tension"
[rod]
length_m = 1.0
density_kg_m3 = 6450.0
[loading]
kind = "traction"
times_ms = [0.0, 0.075]
values_MPa = [500.0, 1000.0]
[output]
end_time_ms = 0.3
profile_times_ms = [0.15, 0.3]
)";

// Expect load_case_text(text, overrides) to throw an InputError whose key is `key` and whose
// message contains `needle`.
// f throws an InputError under key: one line, starting with prefix (where the value came from)
// and holding needle.
void expect_input_error(const std::function<void()>& f, const std::string& key, const std::string& prefix,
                        const std::string& needle) {
  try {
    f();
    BOOST_ERROR("no error for key " << key);
  } catch (const InputError& e) {
    BOOST_TEST(e.key() == key);
    BOOST_TEST(std::string(e.what()).find(needle) != std::string::npos, "message: " << e.what());
    BOOST_TEST(std::string(e.what()).find('\n') == std::string::npos);
    BOOST_TEST(std::string(e.what()).rfind(prefix, 0) == 0, "message: " << e.what());
  }
}

void expect_error(const std::string& text, const std::vector<std::string>& sets, const std::string& key,
                  const std::string& needle) {
  // The message names where the value came from: --set for an override, else the file (with
  // the line where the key stands in it).
  bool from_set = false;
  for (const auto& s : sets) from_set |= s.rfind(key + "=", 0) == 0;
  expect_input_error([&] { io::load_case_text(text, "case.toml", sets); }, key, from_set ? "--set: " : "case.toml",
                     needle);
}

}  // namespace

BOOST_AUTO_TEST_CASE(reads_a_scene_in_si) {
  const auto lc = io::load_case_text(base, "cases/fig10.toml");
  BOOST_TEST(lc.scene.name == "fig10");
  BOOST_TEST(lc.scene.material.E_A == 53453e6);
  BOOST_TEST(lc.scene.loading.history.value(0.1e-3) == 1000e6);
  BOOST_TEST(lc.scene.output.end_time == 0.3e-3, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(lc.scene.output.profile_times.size() == 2u);
  BOOST_TEST(lc.resolved_toml.find("E_A_MPa = 53453") != std::string::npos);
  BOOST_TEST(lc.resolved_json.find("\"sigma_y0_p_MPa\"") != std::string::npos);
}

BOOST_AUTO_TEST_CASE(compression_preset) {
  auto text = base;
  text.replace(text.find("niti-tension"), 12, "niti-compression");
  const auto lc = io::load_case_text(text, "c.toml");
  BOOST_TEST(lc.scene.material.E_A == 37130e6);
  BOOST_TEST(lc.scene.material.E_M == 19280e6);
  BOOST_TEST(lc.scene.material.sigma_y0_p == 1550e6);
}

BOOST_AUTO_TEST_CASE(overrides_by_dotted_path) {
  const auto lc = io::load_case_text(base, "c.toml",
                                     {"material.E_A_MPa=60000", "physics.plasticity=false", "solver.rod=mol",
                                      "solver.point_integrator=\"cvode-bdf\"", "output.gauges_m=[0.1, 0.2]",
                                      "rod.cells=64"});
  BOOST_TEST(lc.scene.material.E_A == 60000e6);
  BOOST_TEST(!lc.scene.physics.plasticity);
  BOOST_TEST(name_of(lc.scene.solver.rod) == "mol");
  BOOST_TEST(name_of(lc.scene.solver.point_integrator) == "cvode-bdf");
  BOOST_TEST(lc.scene.output.gauges.size() == 2u);
  BOOST_TEST(lc.scene.rod.cells == 64);
  BOOST_TEST(lc.resolved_toml.find("E_A_MPa = 60000") != std::string::npos);
}

BOOST_AUTO_TEST_CASE(syntax_error) {
  try {
    io::load_case_text("[material\npreset = 1", "case.toml");
    BOOST_ERROR("no error");
  } catch (const InputError& e) {
    BOOST_TEST(e.key().find("line 1") != std::string::npos);
    BOOST_TEST(std::string(e.what()).find("TOML syntax error") != std::string::npos);
  }
}

BOOST_AUTO_TEST_CASE(unreadable_file) {
  try {
    io::load_case("/nonexistent/dir/case.toml");
    BOOST_ERROR("no error");
  } catch (const InputError& e) {
    BOOST_TEST(e.file() == "/nonexistent/dir/case.toml");
    BOOST_TEST(e.reason().find("cannot read") != std::string::npos);
  }
}

BOOST_AUTO_TEST_CASE(unknown_key_names_the_nearest) {
  auto text = base;
  text.insert(text.find("[rod]"), "E_A_Mpa = 5\n");
  expect_error(text, {}, "material.E_A_Mpa", "did you mean material.E_A_MPa?");
  expect_error(base, {"rod.lenght_m=2"}, "rod.lenght_m", "did you mean rod.length_m?");
  expect_error(base + "[solvr]\nrod = \"mpm\"\n", {}, "solvr", "did you mean [solver]?");
}

BOOST_AUTO_TEST_CASE(wrong_types) {
  expect_error(base, {"material.E_A_MPa=\"big\""}, "material.E_A_MPa", "expected a number");
  expect_error(base, {"rod.cells=10.5"}, "rod.cells", "expected an integer");
  expect_error(base, {"physics.plasticity=1"}, "physics.plasticity", "expected a boolean");
  expect_error(base, {"solver.rod=3"}, "solver.rod", "expected a string");
  expect_error(base, {"solver.rod=mmp"}, "solver.rod", "did you mean \"mpm\"?");
  expect_error(base, {"loading.values_m_per_s=[1.0, 2.0]"}, "loading.values_m_per_s", "use values_MPa");
}

BOOST_AUTO_TEST_CASE(missing_required_keys) {
  auto no_end = base;
  no_end.erase(no_end.find("end_time_ms = 0.3\n"), 18);
  expect_error(no_end, {}, "output.end_time_ms", "missing required key");
  auto no_preset = base;
  no_preset.erase(no_preset.find("preset = \"niti-tension\"\n"), 24);
  expect_error(no_preset, {}, "material.preset", "missing required key");
  auto no_values = base;
  no_values.erase(no_values.find("values_MPa = [500.0, 1000.0]\n"), 29);
  expect_error(no_values, {}, "loading.values_MPa", "missing required key");
}

BOOST_DATA_TEST_CASE(non_physical_values,
                     bdata::make(std::vector<std::string>{"material.E_A_MPa=-5", "material.E_M_MPa=0",
                                                          "rod.density_kg_m3=0", "rod.length_m=-1",
                                                          "material.eps_m=0", "material.n1=0", "material.n2=-3",
                                                          "material.Z1_MPa=0"}),
                     set) {
  const std::string key = set.substr(0, set.find('='));
  expect_error(base, {set}, key, "must be positive");
}

BOOST_AUTO_TEST_CASE(inconsistent_values) {
  expect_error(base, {"material.sigma_f0_tr_MPa=300"}, "material.sigma_f0_tr_MPa", "must not be below sigma_s0_tr_MPa");
  expect_error(base, {"loading.times_ms=[0.1, 0.05]"}, "loading.times_ms", "increase strictly");
  expect_error(base, {"output.profile_times_ms=[0.15, 0.5]"}, "output.profile_times_ms", "past end_time_ms");
  expect_error(base, {"loading.times_ms=[0.0]"}, "loading.values_MPa", "as many values");
  expect_error(base, {"output.gauges_m=[2.0]"}, "output.gauges_m", "outside the rod");
  expect_error(base, {"material.preset=niti-steel"}, "material.preset", "niti-tension");
}

// The rod solvers' options are checked at load under their keys (the solvers do not re-check
// them; these assertions were made on run_mpm and run_mol before issue #16).
BOOST_AUTO_TEST_CASE(rod_solver_options_are_checked_at_load) {
  // MPM (was tests/rod/mpm/test_mpm_elastic.cpp, bad_input_is_an_input_error and
  // step_above_stable_limit's rod.cfl = 1.5).
  expect_error(base, {"solver.mpm_update=usx"}, "solver.mpm_update", "unknown value");
  expect_error(base, {"solver.mpm_shape=cubic"}, "solver.mpm_shape", "unknown value");
  expect_error(base, {"solver.mpm_traction=somewhere"}, "solver.mpm_traction", "unknown value");
  expect_error(base, {"rod.cells=0"}, "rod.cells", "must be an integer in 1..");
  expect_error(base, {"rod.cfl=1.5"}, "rod.cfl", "must be at most 1");
  expect_error(base, {"rod.particles_per_cell=17"}, "rod.particles_per_cell", "must be in 1..16");
  expect_error(base, {"solver.mpm_shape=gimp", "rod.particles_per_cell=1"}, "rod.particles_per_cell",
               "GIMP");
  expect_error(base, {"rod.cells=4", "solver.mpm_traction_layers=5"}, "solver.mpm_traction_layers",
               "at most rod.cells");
  // MOL (was tests/rod/mol/test_mol_elastic.cpp, unknown_names_are_input_errors, and
  // tests/rod/mol/test_mol_ssp.cpp, split_needs_the_nominal_rate_source).
  expect_error(base, {"solver.rod=mol", "solver.mol_integrator=rk4"}, "solver.mol_integrator", "unknown value");
  expect_error(base, {"solver.rod=mol", "solver.mol_scheme=weno"}, "solver.mol_scheme", "unknown value");
  expect_error(base, {"solver.rod=mol", "solver.mol_limiter=superbee2"}, "solver.mol_limiter", "unknown value");
  expect_error(base, {"solver.rod=mol", "rod.cells=1"}, "rod.cells", "at least 2 cells");
  expect_error(base, {"solver.rod=mol", "solver.mol_integrator=split", "material.rate_source=local"},
               "solver.mol_integrator", "needs material.rate_source = \"nominal\"");
}

BOOST_AUTO_TEST_CASE(nearest_key) {
  BOOST_TEST(io::nearest("cels", {"cells", "cfl", "length_m"}) == "cells");
  BOOST_TEST(io::nearest("zzzzzzzz", {"cells", "cfl"}).empty());
}

// A run killed by a signal leaves its staging directory `.<out>.staging-<pid>-<hex>` beside
// --out; the next stage for the same --out removes it when that process is gone, and leaves the
// stages of live processes (a parallel run) alone.
BOOST_AUTO_TEST_CASE(stale_staging_of_a_dead_process_is_removed) {
  namespace fs = std::filesystem;
  const fs::path root = fs::temp_directory_path() / ("smawave_stage_" + std::to_string(::getpid()));
  fs::remove_all(root);
  fs::create_directories(root);
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  BOOST_REQUIRE(child > 0);
  ::waitpid(child, nullptr, 0);  // `child` is now the pid of a process that no longer exists
  const fs::path dead = root / (".out.staging-" + std::to_string(child) + "-abc");
  const fs::path live = root / (".out.staging-" + std::to_string(::getpid()) + "-def");
  const fs::path other = root / (".other.staging-" + std::to_string(child) + "-abc");
  for (const auto& d : {dead, live, other}) {
    fs::create_directories(d);
    std::ofstream(d / "x.csv") << "1\n";
  }
  {
    io::OutputStage stage(root / "out");
    BOOST_TEST(!fs::exists(dead));
    BOOST_TEST(fs::exists(live));
    BOOST_TEST(fs::exists(other));
  }
  fs::remove_all(root);
}

BOOST_AUTO_TEST_CASE(every_key_explains_itself) {
  const auto infos = io::key_infos();
  BOOST_TEST(infos.size() == io::known_keys().size());
  for (const auto& k : infos) {
    BOOST_TEST_CONTEXT(k.path) {
      BOOST_TEST(!k.type.empty());
      BOOST_TEST(k.description.size() > 10u);
      // Only the loading history has no default.
      if (k.path.rfind("loading.", 0) != 0 || k.path == "loading.kind" || k.path == "loading.ramp")
        BOOST_TEST(!k.default_text.empty());
      // A key that spells a unit in its name has that unit.
      for (const char* u : {"_MPa", "_ms", "_m_per_s", "_kg_m3", "_per_s", "_us", "_GiB"})
        if (k.path.size() > std::string(u).size() &&
            k.path.compare(k.path.size() - std::string(u).size(), std::string::npos, u) == 0)
          BOOST_TEST(!k.unit.empty());
      // Free-form strings: an ARKODE table name, the [calibration] lists (checked at load).
      if (k.type == "string" && k.path != "solver.butcher_table" && k.path.rfind("calibration.", 0) != 0)
        BOOST_TEST(!k.choices.empty());
    }
  }
}

BOOST_AUTO_TEST_CASE(the_template_is_a_case_with_every_default) {
  const auto lc = io::load_case_text(io::case_template(), "template.toml");
  const Scene defaults;
  BOOST_TEST(lc.scene.material.E_A == defaults.material.E_A);
  BOOST_TEST(lc.scene.rod.cells == defaults.rod.cells);
  BOOST_TEST(name_of(lc.scene.solver.mol_integrator) == name_of(defaults.solver.mol_integrator));
  BOOST_TEST(lc.scene.limits.memory_GiB == defaults.limits.memory_GiB);
  for (const auto& k : io::known_keys())
    if (k != "loading.values_m_per_s") BOOST_TEST(io::case_template().find("\n" + k.substr(k.find('.') + 1) + " = ") != std::string::npos, k);
}

// point.control is a choice through its registry, refused at load under its key; so are a zero
// peak for the chosen control and too few samples (the driver does not check them again).
BOOST_AUTO_TEST_CASE(point_options_are_checked_at_load) {
  expect_error(base, {"point.control=torque"}, "point.control", "unknown value (known: strain, stress)");
  expect_error(base, {"point.control=stress"}, "point.stress_max_MPa", "must be nonzero for control = \"stress\"");
  expect_error(base, {"point.strain_max=0"}, "point.strain_max", "must be nonzero for control = \"strain\"");
  expect_error(base, {"point.samples=1"}, "point.samples", "");
  expect_error(base, {"loading.kind=torque"}, "loading.kind", "unknown value (known: traction, velocity)");
  expect_error(base, {"material.rate_source=global"}, "material.rate_source", "unknown value (known: nominal, local)");
}

// A scene changed in code (a study's cells, tolerances, integrator) is checked as a loaded one
// is: each key's range in its unit, then the checks across keys; the message names the case and
// who edited it, the key and the value. A good edit keeps the scene's values as they are.
BOOST_AUTO_TEST_CASE(edited_scenes_are_checked_as_loaded_ones) {
  const Scene s = io::load_case_text(base, "case.toml").scene;
  const Scene ok = config::edit_scene(s, [](Scene& e) { e.rod.cells = 123; }, "study");
  BOOST_TEST(ok.rod.cells == 123);
  BOOST_TEST(ok.material.E_A == s.material.E_A);
  BOOST_TEST(ok.loading.history.values() == s.loading.history.values());
  auto expect_edit_error = [&](const config::SceneEdit& edit, const std::string& key, const std::string& needle) {
    expect_input_error([&] { config::edit_scene(s, edit, "study"); }, key, "case.toml (study)", needle);
  };
  expect_edit_error([](Scene& e) { e.rod.cells = 0; }, "rod.cells", "must be an integer in 1..");
  expect_edit_error([](Scene& e) { e.solver.rod = RodSolver::mol; e.rod.cells = 1; }, "rod.cells", "at least 2 cells");
  expect_edit_error([](Scene& e) { e.rod.cfl = 1.5; }, "rod.cfl", "must be at most 1");
  expect_edit_error([](Scene& e) { e.solver.rtol = -1.0; }, "solver.rtol", "must be positive");
  // The typed edit of load_case (the validation jobs' solver) gets the same key checks.
  expect_input_error([] { io::load_case_text(base, "case.toml", {}, [](Scene& e) { e.rod.cells = 0; }); }, "rod.cells",
                     "case.toml (edited)", "must be an integer in 1..");
}

// Every case file's scene passes the edited-scene check unchanged (the round trip of its keys
// through their units refuses nothing a load accepts).
BOOST_AUTO_TEST_CASE(every_case_passes_the_edit_check) {
  namespace fs = std::filesystem;
  int n = 0;
  for (const auto& f : fs::directory_iterator(fs::path(SMAWAVE_SOURCE_DIR) / "cases")) {
    if (f.path().extension() != ".toml") continue;
    const Scene s = io::load_case(f.path().string()).scene;
    try {
      config::edit_scene(s, [](Scene&) {}, "test");
    } catch (const InputError& e) {
      BOOST_ERROR(f.path().filename() << ": " << e.what());
    }
    ++n;
  }
  BOOST_TEST(n > 10);
}
