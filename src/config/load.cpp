// Reading a case: the file's text, the --set overrides, unknown keys, every key through the
// schema, the checks that involve more than one key, and the resolved scene for the manifest.
#include <algorithm>
#include <cmath>
#include <functional>
#include <iterator>
#include <map>
#include <sstream>

#include <fmt/format.h>

#include "smawave/config/toml.hpp"
#include "smawave/core/error.hpp"
#include "smawave/core/registry.hpp"
#include "smawave/core/units.hpp"
#include "smawave/point/integrator.hpp"
#include "smawave/rod/run.hpp"
#include "schema.hpp"

namespace smawave::config {

using namespace detail;

namespace {

// Where each key's value came from, so that a message names the file and line, or --set, and
// shows the value as the user wrote it.
struct Origins {
  std::string file;
  std::vector<std::string> lines;           // the case file's text, by line
  std::map<std::string, std::string> sets;  // dotted key -> value text of --set
  const toml::table* root = nullptr;

  const toml::node* node(const std::string& key) const {
    return root ? root->at_path(key).node() : nullptr;
  }
  std::string where(const std::string& key) const {
    if (sets.count(key)) return "--set";
    if (const auto* n = node(key); n && n->source().begin.line > 0)
      return fmt::format("{}:{}", file, n->source().begin.line);
    return file;
  }
  // The value as written: the --set text, or the characters of the value in the file.
  std::string written(const std::string& key, const std::string& fallback) const {
    if (auto it = sets.find(key); it != sets.end()) return it->second;
    const auto* n = node(key);
    if (!n) return fallback;
    const auto& src = n->source();
    const auto line = static_cast<std::size_t>(src.begin.line);
    if (line == 0 || line > lines.size() || src.end.line != src.begin.line || src.end.column <= src.begin.column)
      return fallback;
    const std::string& text = lines[line - 1];
    const auto b = static_cast<std::size_t>(src.begin.column - 1), e = static_cast<std::size_t>(src.end.column - 1);
    return b < text.size() ? text.substr(b, std::min(e, text.size()) - b) : fallback;
  }
  [[noreturn]] void fail(const std::string& key, const std::string& fallback, const std::string& why) const {
    throw InputError(where(key), key, written(key, fallback), why);
  }
};

// Apply one --set override to the parsed table.
void apply_override(toml::table& root, const std::string& spec, Origins& origins) {
  const auto eq = spec.find('=');
  const std::string where = "--set";
  if (eq == std::string::npos || eq == 0)
    throw InputError(where, spec, "", "expected --set KEY=VALUE with a dotted key, e.g. material.E_A_MPa=60000");
  const std::string key = spec.substr(0, eq);
  const std::string text = spec.substr(eq + 1);
  std::vector<std::string> parts;
  for (std::size_t start = 0;;) {
    const auto dot = key.find('.', start);
    parts.push_back(key.substr(start, dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  // The value is read as a TOML value; a bare word that is not TOML is read as a string.
  toml::table holder;
  try {
    holder = toml::parse("v = " + text);
  } catch (const toml::parse_error&) {
    holder.insert_or_assign("v", text);
  }
  if (holder.get("v")->is_table()) throw InputError(where, key, text, "a table cannot be set with --set");
  toml::table* tab = &root;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    if (parts[i].empty()) throw InputError(where, key, text, "empty component in dotted key");
    toml::node* n = tab->get(parts[i]);
    if (!n) {
      tab->insert(parts[i], toml::table{});
      n = tab->get(parts[i]);
    }
    if (!n->is_table()) throw InputError(where, key, text, fmt::format("{} is not a table", parts[i]));
    tab = n->as_table();
  }
  if (parts.back().empty()) throw InputError(where, key, text, "empty component in dotted key");
  tab->insert_or_assign(parts.back(), *holder.get("v"));
  origins.sets[key] = text;
}

void check_unknown_keys(const toml::table& root, const Origins& o) {
  std::vector<std::string> tables, all = known_keys();
  for (const auto& k : schema())
    if (std::find(tables.begin(), tables.end(), k.table) == tables.end()) tables.push_back(k.table);
  for (auto&& [k, v] : root) {
    const std::string key(k.str());
    if (std::find(meta_keys().begin(), meta_keys().end(), key) != meta_keys().end()) continue;
    if (!v.is_table()) {
      if (std::find(tables.begin(), tables.end(), key) != tables.end())
        o.fail(key, node_text(v), "expected a table [" + key + "]");
      auto near = nearest(key, all);
      if (near.empty()) near = nearest(key, meta_keys());
      o.fail(key, node_text(v), "unknown key" + (near.empty() ? std::string{} : "; did you mean " + near + "?"));
    }
    if (std::find(tables.begin(), tables.end(), key) == tables.end()) {
      const auto near = nearest(key, tables);
      throw InputError(o.where(key), key, "{table}",
                       "unknown table" + (near.empty() ? std::string{} : "; did you mean [" + near + "]?"));
    }
    for (auto&& [sk, sv] : *v.as_table()) {
      const std::string path = key + "." + std::string(sk.str());
      if (find_key(path)) continue;
      std::vector<std::string> same_table;
      for (const auto& kk : schema())
        if (kk.table == key) same_table.push_back(kk.path());
      auto near = nearest(path, same_table);
      if (near.empty()) near = nearest(path, all);
      o.fail(path, node_text(sv), "unknown key" + (near.empty() ? std::string{} : "; did you mean " + near + "?"));
    }
  }
}

std::string list_text(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

// Checks that involve more than one key, or one key and the solver that reads it. Every option
// is checked here, at load, under its real key, so solvers receive values they can use.
using Fail = std::function<void(const std::string& key, double v, const std::string& why)>;

void validate_material_and_output(const Scene& s, const Origins& o, const Fail& fail) {
  const auto& m = s.material;
  if (m.sigma_f0_tr < m.sigma_s0_tr)
    fail("material.sigma_f0_tr_MPa", units::Pa_to_MPa(m.sigma_f0_tr),
         fmt::format("must not be below sigma_s0_tr_MPa = {:g}", units::Pa_to_MPa(m.sigma_s0_tr)));
  if (s.rod.cfl > 1.0 && !s.solver.force_dt)
    fail("rod.cfl", s.rod.cfl, "must be at most 1 (set solver.force_dt = true for stability studies)");
  for (double t : s.output.profile_times)
    if (t > s.output.end_time * (1 + 1e-12))
      fail("output.profile_times_ms", units::s_to_ms(t),
           fmt::format("output time is past end_time_ms = {:g}", units::s_to_ms(s.output.end_time)));
  for (double g : s.output.gauges)
    if (g > s.rod.length * (1 + 1e-12))
      fail("output.gauges_m", g, fmt::format("gauge is outside the rod (length_m = {:g})", s.rod.length));
  for (std::size_t i = 1; i < s.output.profile_times.size(); ++i)
    if (!(s.output.profile_times[i] > s.output.profile_times[i - 1]))
      fail("output.profile_times_ms", units::s_to_ms(s.output.profile_times[i]), "times must increase strictly");
  if (s.output.profile_points == 1)
    fail("output.profile_points", 1, "must be 0 (one sample per cell) or at least 2");
  if (s.output.xt_columns == 1)
    fail("output.xt_columns", 1, "must be 0 (automatic) or at least 2");
  if (s.output.fields == FieldFormat::none && s.output.field_interval > 0.0)
    fail("output.field_interval_ms", units::s_to_ms(s.output.field_interval),
         "only with output.fields = \"hdf5\" (output.fields is \"none\")");
  if (s.output.field_interval > s.output.end_time * (1 + 1e-12))
    fail("output.field_interval_ms", units::s_to_ms(s.output.field_interval),
         fmt::format("is past end_time_ms = {:g} (no snapshot after t = 0)", units::s_to_ms(s.output.end_time)));
  if (s.output.fields == FieldFormat::hdf5 && !entry_of(rod_solvers(), s.solver.rod).has_fields)
    o.fail("output.fields", "\"hdf5\"",
           "the exact reference has no cells or particles to write; full fields are for solver.rod = mpm or mol");
}

// "arkode-dirk and arkode-erk": the point integrators that take a Butcher table.
std::string with_tables() {
  const auto names = names_where(point_integrators(), [](const auto& e) { return e.traits.tables != ButcherFamily::none; });
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i) out += (i == 0 ? "" : i + 1 == names.size() ? " and " : ", ") + names[i];
  return out;
}

// Integrator choices against their registries' traits.
void validate_integrators(const Scene& s, const Origins& o, const Fail& fail) {
  const auto& po = s.solver.point;
  if (!po.butcher_table.empty()) {
    const auto& pi = point_integrator_entry(s.solver.point_integrator);
    if (pi.traits.tables == ButcherFamily::none)
      o.fail("solver.butcher_table", po.butcher_table,
             "only " + with_tables() + " take a Butcher table (solver.point_integrator = " + std::string(pi.name) + ")");
    const bool dirk = pi.traits.tables == ButcherFamily::dirk;
    const auto& names = arkode_table_names(dirk);
    if (std::find(names.begin(), names.end(), po.butcher_table) == names.end()) {
      const std::string near = nearest(po.butcher_table, names);
      o.fail("solver.butcher_table", po.butcher_table,
             fmt::format("unknown {} table{} (known: {})", dirk ? "DIRK" : "ERK",
                         near.empty() ? "" : "; did you mean \"" + near + "\"?", list_text(names)));
    }
  }
  if (po.order != 0 && (po.order < 2 || po.order > 5)) fail("solver.order", po.order, "must be 0 (default) or 2..5");
  if (s.solver.mol_order != 0 && (s.solver.mol_order < 2 || s.solver.mol_order > 5))
    fail("solver.mol_order", s.solver.mol_order, "must be 0 (default) or 2..5");
}

// The point path and the rod solvers' own requirements.
void validate_path_and_solvers(const Scene& s, const Origins& o, const Fail& fail) {
  if (s.point.control == PathControl::strain && !(std::abs(s.point.strain_max) > 0.0))
    fail("point.strain_max", s.point.strain_max, "must be nonzero for control = \"strain\"");
  if (s.point.control == PathControl::stress && !(std::abs(s.point.stress_max) > 0.0))
    fail("point.stress_max_MPa", units::Pa_to_MPa(s.point.stress_max), "must be nonzero for control = \"stress\"");
  const auto& r = s.rod;
  if (s.solver.rod == RodSolver::mpm) {
    if (r.particles_per_cell > 16) fail("rod.particles_per_cell", r.particles_per_cell, "must be in 1..16");
    if (s.solver.mpm_shape == MpmShape::gimp && r.particles_per_cell < 2)
      fail("rod.particles_per_cell", r.particles_per_cell,
           "GIMP (solver.mpm_shape) needs at least 2 particles per cell (particle size <= cell size / 2)");
    if (s.solver.mpm_hourglass > 0.0 &&
        (s.solver.mpm_shape != MpmShape::gimp || s.solver.mpm_update != MpmUpdate::musl))
      fail("solver.mpm_hourglass", s.solver.mpm_hourglass,
           "needs solver.mpm_shape = \"gimp\" and solver.mpm_update = \"musl\" (it moves the GIMP domain corners)");
    if (s.solver.mpm_hourglass > 0.0 && s.physics.elastic())
      fail("solver.mpm_hourglass", s.solver.mpm_hourglass,
           "acts on the particles' inelastic histories: this scene has none (physics.transformation and "
           "physics.plasticity are off)");
    if (s.solver.mpm_traction_layers > r.cells)
      fail("solver.mpm_traction_layers", s.solver.mpm_traction_layers,
           fmt::format("must be at most rod.cells = {}", r.cells));
  }
  if (s.solver.rod == RodSolver::mol && r.cells < 2) fail("rod.cells", r.cells, "the MOL rod needs at least 2 cells");
  if (s.solver.rod == RodSolver::mol && s.solver.mol_integrator == MolIntegrator::split &&
      s.material.rate_source == RateSource::local)
    o.fail("solver.mol_integrator", "split",
           "the split relaxation runs at zero strain rate and needs material.rate_source = \"nominal\" (use imex or bdf)");
  const auto& h = s.loading.history;
  const std::string values_key =
      s.loading.kind == LoadKind::traction ? "loading.values_MPa" : "loading.values_m_per_s";
  if (s.solver.rod == RodSolver::reference && !h.empty()) {
    if (h.max_abs() == 0.0) o.fail(values_key, "0", "the reference needs a nonzero load");
    bool pos = false, neg = false;
    for (double v : h.values()) (v > 0.0 ? pos : neg) |= v != 0.0;
    if (pos && neg)
      o.fail(values_key, "", "the reference covers monotone loading in one direction only (mixed signs)");
  }
}

void validate(const Scene& s, const Origins& o) {
  const Fail fail = [&](const std::string& key, double v, const std::string& why) {
    o.fail(key, fmt::format("{:g}", v), why);
  };
  validate_material_and_output(s, o, fail);
  validate_integrators(s, o, fail);
  validate_path_and_solvers(s, o, fail);
}

// Every schema key of the scene with its value, in the key's unit (the resolved scene).
void write_keys(const Scene& s, toml::table& t) {
  for (const auto& k : schema()) {
    if (!t.get(k.table)) t.insert(k.table, toml::table{});
    k.get(s, *t.get(k.table)->as_table());
  }
}

// Reads every key of `root` into `s` through the schema (its type and range checks).
void read_keys(const toml::table& root, Scene& s, LoadingScratch& scratch, const Origins& origins) {
  g_loading = &scratch;
  try {
    for (const auto& k : schema()) {
      const toml::node* n = root.at_path(k.path()).node();
      if (n) k.set(s, *n);
    }
  } catch (const KeyError& e) {
    g_loading = nullptr;
    origins.fail(e.key, e.value, e.reason);
  }
  g_loading = nullptr;
}

// The key checks of a scene changed in code: each key's value written back in its unit and read
// again through the schema into a scratch scene (the scene keeps its own values).
void check_keys(const Scene& s, const Origins& origins) {
  toml::table t;
  write_keys(s, t);
  if (s.loading.history.empty()) t.erase("loading");  // a point scene has no history (as in its file)
  Scene scratch;
  LoadingScratch loading;
  read_keys(t, scratch, loading, origins);
}

// The MPM keys whose default depends on the shape, update and physics (scene.hpp): the key, its
// member and its default.
struct SchemeDefault {
  const char* key;
  double SolverOptions::*member;
  double (*value)(const SolverOptions&, const Physics&) noexcept;
};
constexpr SchemeDefault kSchemeDefaults[] = {
    {"solver.mpm_hourglass", &SolverOptions::mpm_hourglass, default_hourglass},
    {"solver.mpm_viscosity_linear", &SolverOptions::mpm_viscosity_linear, default_viscosity_linear},
    {"solver.mpm_viscosity_quadratic", &SolverOptions::mpm_viscosity_quadratic, default_viscosity_quadratic},
    {"solver.mpm_cell_mix", &SolverOptions::mpm_cell_mix, default_cell_mix},
};
constexpr std::size_t kNumSchemeDefaults = std::size(kSchemeDefaults);
// Which of them a scene has at its default, and their values.
struct AtDefault {
  bool at[kNumSchemeDefaults] = {};
  double value[kNumSchemeDefaults] = {};
};
AtDefault at_default(const Scene& s, const bool* given = nullptr) {
  AtDefault a;
  for (std::size_t k = 0; k < kNumSchemeDefaults; ++k) {
    const SchemeDefault& d = kSchemeDefaults[k];
    a.value[k] = s.solver.*d.member;
    a.at[k] = given ? !given[k] : a.value[k] == d.value(s.solver, s.physics);
  }
  return a;
}
// After a typed edit: a key at its default (`before`) that the edit left alone follows the edited
// shape, update and physics.
void follow_scheme_defaults(const AtDefault& before, Scene& s) {
  for (std::size_t k = 0; k < kNumSchemeDefaults; ++k) {
    const SchemeDefault& d = kSchemeDefaults[k];
    if (before.at[k] && s.solver.*d.member == before.value[k]) s.solver.*d.member = d.value(s.solver, s.physics);
  }
}

LoadedCase load_table(toml::table root, Origins& origins, const std::vector<std::string>& overrides,
                      const SceneEdit& edit) {
  const std::string& file = origins.file;
  origins.root = &root;
  for (const auto& o : overrides) apply_override(root, o, origins);
  check_unknown_keys(root, origins);
  // A rod scene (one with a [loading] history) says how long it runs; a point path does not need it.
  if (root.get("loading") && !root["output"]["end_time_ms"])
    throw InputError(file, "output.end_time_ms", "", "missing required key (a rod scene says how long it runs)");
  if (!root.get("material") || !root["material"]["preset"])
    throw InputError(file, "material.preset", "", "missing required key (niti-tension or niti-compression)");

  LoadedCase out;
  Scene& s = out.scene;
  s.source = file;
  {
    auto slash = file.find_last_of('/');
    std::string stem = file.substr(slash == std::string::npos ? 0 : slash + 1);
    if (auto dot = stem.rfind(".toml"); dot != std::string::npos) stem = stem.substr(0, dot);
    s.name = stem;
  }
  if (auto t = root["title"].value<std::string>()) s.title = *t;
  LoadingScratch scratch;
  read_keys(root, s, scratch, origins);
  if (root.get("loading")) {
    if (!scratch.have_times) throw InputError(file, "loading.times_ms", "", "missing required key");
    if (!scratch.have_values)
      throw InputError(file, s.loading.kind == LoadKind::traction ? "loading.values_MPa" : "loading.values_m_per_s",
                       "", "missing required key");
    if (scratch.times.size() != scratch.values.size())
      throw InputError(file, scratch.values_key, fmt::format("{} values", scratch.values.size()),
                       fmt::format("must have as many values as loading.times_ms ({})", scratch.times.size()));
    s.loading.history = History(scratch.times, scratch.values, scratch.ramp);
  }
  // The point path runs in the direction of strain_max.
  if (s.output.profile_times.empty()) s.output.profile_times = {s.output.end_time};
  if (s.output.gauges.empty())
    s.output.gauges = {0.25 * s.rod.length, 0.5 * s.rod.length, 0.75 * s.rod.length};
  // solver.rtol also sets the point integrator's, unless point_rtol is given.
  if (!root.at_path("solver.point_rtol").node() && root.at_path("solver.rtol").node())
    s.solver.point.rtol = s.solver.rtol;
  // solver.mpm_hourglass, mpm_viscosity_linear, mpm_viscosity_quadratic, mpm_cell_mix not given:
  // the defaults of the scene's shape, update and physics.
  bool given[kNumSchemeDefaults];
  for (std::size_t k = 0; k < kNumSchemeDefaults; ++k) {
    given[k] = origins.node(kSchemeDefaults[k].key) != nullptr;
    if (!given[k]) s.solver.*kSchemeDefaults[k].member = kSchemeDefaults[k].value(s.solver, s.physics);
  }
  if (edit) {  // typed edits: after every override, checked as the file's values are
    const AtDefault before = at_default(s, given);
    edit(s);
    follow_scheme_defaults(before, s);
    check_keys(s, Origins{file + " (edited)", {}, {}, nullptr});
  }
  validate(s, origins);

  // The resolved scene: every schema key with its value.
  toml::table resolved;
  for (const char* mk : {"title", "description", "figure"})
    if (auto n = root.get(mk)) resolved.insert(mk, *n);
  write_keys(s, resolved);
  std::ostringstream ts, js;
  ts << toml::toml_formatter{resolved};
  js << toml::json_formatter{resolved};
  out.resolved_toml = ts.str();
  out.resolved_json = js.str();
  return out;
}

}  // namespace

LoadedCase load_case(const std::string& path, const std::vector<std::string>& overrides, const SceneEdit& edit) {
  return load_case_text(read_case_text(path), path, overrides, edit);
}

Scene edit_scene(const Scene& base, const SceneEdit& edit, const std::string& who) {
  Scene s = base;
  edit(s);
  follow_scheme_defaults(at_default(base), s);
  const Origins origins{(base.source.empty() ? base.name : base.source) + " (" + who + ")", {}, {}, nullptr};
  check_keys(s, origins);
  validate(s, origins);
  return s;
}

LoadedCase load_case_text(const std::string& text, const std::string& name,
                          const std::vector<std::string>& overrides, const SceneEdit& edit) {
  toml::table root = parse_toml(text, name);
  Origins origins;
  origins.file = name;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) origins.lines.push_back(line);
  return load_table(std::move(root), origins, overrides, edit);
}

}  // namespace smawave::config
