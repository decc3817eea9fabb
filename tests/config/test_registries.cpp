// The registries and the case schema: every choice key offers exactly its registry's names, every
// name of every registry loads into its enum and prints back through the registry, and the
// conversions of core/registry.hpp refuse what they do not know.
#define BOOST_TEST_MODULE config
#include <boost/test/unit_test.hpp>

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "smawave/config/case.hpp"
#include "smawave/core/error.hpp"
#include "smawave/core/registry.hpp"
#include "smawave/material/params.hpp"
#include "smawave/point/integrator.hpp"
#include "smawave/reference/reference.hpp"
#include "smawave/rod/registry.hpp"
#include "smawave/rod/run.hpp"

using namespace smawave;

namespace {

const std::string kCase = R"(
[material]
preset = "niti-tension"
[loading]
kind = "traction"
times_ms = [0.0]
values_MPa = [300.0]
[output]
end_time_ms = 0.1
)";

// Each choice key, its registry's names and how to read the loaded scene's value back as a name.
struct ChoiceKey {
  std::vector<std::string> names;
  std::function<std::string(const Scene&)> value;
};

std::map<std::string, ChoiceKey> choice_keys() {
  return {
      {"solver.rod", {rod_solver_names(), [](const Scene& s) { return name_of(s.solver.rod); }}},
      {"solver.point_integrator",
       {point_integrator_names(), [](const Scene& s) { return name_of(s.solver.point_integrator); }}},
      {"solver.mol_integrator", {mol_integrator_names(), [](const Scene& s) { return name_of(s.solver.mol_integrator); }}},
      {"solver.mol_ssp", {names_of(mol_ssp_tables()), [](const Scene& s) { return name_of(s.solver.mol_ssp); }}},
      {"solver.mol_scheme", {names_of(mol_schemes()), [](const Scene& s) { return name_of(s.solver.mol_scheme); }}},
      {"solver.mol_limiter", {names_of(mol_limiters()), [](const Scene& s) { return name_of(s.solver.mol_limiter); }}},
      {"solver.mpm_update", {names_of(mpm_updates()), [](const Scene& s) { return name_of(s.solver.mpm_update); }}},
      {"solver.mpm_shape", {names_of(mpm_shapes()), [](const Scene& s) { return name_of(s.solver.mpm_shape); }}},
      {"solver.mpm_traction", {names_of(mpm_tractions()), [](const Scene& s) { return name_of(s.solver.mpm_traction); }}},
      {"solver.mpm_strain", {names_of(mpm_strains()), [](const Scene& s) { return name_of(s.solver.mpm_strain); }}},
      {"solver.backbone", {names_of(backbones()), [](const Scene& s) { return name_of(s.solver.backbone); }}},
      {"output.fields", {{"none", "hdf5"}, [](const Scene& s) { return config::name_of(s.output.fields); }}},
      {"material.preset", {preset_names(), [](const Scene& s) { return s.material.preset; }}},
  };
}

}  // namespace

BOOST_AUTO_TEST_CASE(every_choice_key_offers_its_registry) {
  const auto keys = choice_keys();
  std::size_t seen = 0;
  for (const auto& info : config::key_infos()) {
    const auto it = keys.find(info.path);
    if (it == keys.end()) continue;
    ++seen;
    BOOST_TEST(info.choices == it->second.names, boost::test_tools::per_element());
  }
  BOOST_TEST(seen == keys.size());
}

BOOST_AUTO_TEST_CASE(every_name_loads_and_prints_back) {
  for (const auto& [key, ck] : choice_keys()) {
    for (const auto& name : ck.names) {
      // hdf5 fields need a solver with cells (the reference has none): the default MPM rod has.
      const auto lc = config::load_case_text(kCase, "c.toml", {key + "=\"" + name + "\""});
      BOOST_TEST(ck.value(lc.scene) == name, key);
      BOOST_TEST(config::key_value_text(lc.scene, key) == "\"" + name + "\"", key);
      const std::string short_key = key.substr(key.find('.') + 1);
      const bool printed = lc.resolved_toml.find(short_key + " = '" + name + "'") != std::string::npos ||
                           lc.resolved_toml.find(short_key + " = \"" + name + "\"") != std::string::npos;
      BOOST_TEST(printed, key << " = " << name << " in the resolved scene");
    }
  }
}

BOOST_AUTO_TEST_CASE(conversions_refuse_unknown_names_and_ids) {
  BOOST_TEST((parse_name<MolLimiter>("vanleer") == MolLimiter::vanleer));
  BOOST_TEST(find_entry(rod_solvers(), "mpn") == nullptr);
  try {
    parse_name<MpmShape>("cubic", "solver.mpm_shape");
    BOOST_FAIL("no throw");
  } catch (const InputError& e) {
    BOOST_TEST(e.key() == "solver.mpm_shape");
    BOOST_TEST(std::string(e.what()).find("known: linear, gimp, bspline2") != std::string::npos, e.what());
  }
  BOOST_CHECK_THROW(name_of(static_cast<MolLimiter>(99)), InternalError);
}

// Traits that the rest of the program acts on, pinned to what each integrator is.
BOOST_AUTO_TEST_CASE(traits_say_what_the_integrators_are) {
  for (const auto& e : point_integrators()) {
    BOOST_TEST(e.traits.batchable == (e.traits.package != SundialsPackage::none), e.name);
    BOOST_TEST(e.traits.fixed_step == !e.traits.adaptive, e.name);
    BOOST_TEST((e.traits.tables != ButcherFamily::none) == (e.traits.package == SundialsPackage::arkode), e.name);
  }
  BOOST_TEST(names_where(mol_integrators(), [](const auto& e) { return e.traits.fixed_step; }) ==
                 (std::vector<std::string>{"ssp", "split", "local"}),
             boost::test_tools::per_element());
  for (const auto& r : rod_solvers()) BOOST_TEST(r.has_fields == (r.id != RodSolver::reference), r.name);
}

// Typed edits (config::SceneEdit) come after the overrides and go through the same checks and
// into the resolved scene.
BOOST_AUTO_TEST_CASE(typed_edits_are_checked_and_resolved) {
  const auto lc = config::load_case_text(kCase, "c.toml", {}, [](Scene& s) { s.solver.rod = RodSolver::mol; });
  BOOST_TEST(config::key_value_text(lc.scene, "solver.rod") == "\"mol\"");
  BOOST_TEST(lc.resolved_json.find("\"rod\" : \"mol\"") != std::string::npos, lc.resolved_json);
  BOOST_CHECK_THROW(config::load_case_text(kCase, "c.toml", {"rod.cells=1"},
                                           [](Scene& s) { s.solver.rod = RodSolver::mol; }),
                    InputError);
}
