// The validation suite's plan: read and check the suite file (with the case files' TOML reader,
// io/toml_read.hpp), then the job list, every case loaded with its overrides before any job runs.
#include <algorithm>
#include <cmath>
#include <set>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "smawave/core/error.hpp"
#include "smawave/io/output.hpp"
#include "smawave/io/toml_read.hpp"
#include "internal.hpp"

namespace smawave::workflows {
namespace fs = std::filesystem;
using detail::kSuiteSolvers;

namespace {

struct SuiteReader {
  std::string file;

  [[noreturn]] void fail(const std::string& key, const std::string& value, const std::string& why) const {
    throw InputError(file, key, value, why);
  }

  // The numbers of an optional array (empty when absent).
  std::vector<double> numbers(const toml::table& t, const std::string& key, const std::string& path) const {
    std::vector<double> out;
    const toml::node* n = t.get(key);
    if (!n) return out;
    auto arr = n->as_array();
    if (!arr) fail(path, "", "expected an array of numbers");
    for (const auto& el : *arr) {
      const auto v = io::toml_number(el);
      if (!v) fail(path, "", "expected an array of numbers");
      out.push_back(*v);
    }
    return out;
  }

  std::string str(const toml::table& t, const std::string& key, const std::string& path, bool required,
                  const std::string& def = "") const {
    const toml::node* n = t.get(key);
    if (!n) {
      if (required) fail(path, "", "missing required key");
      return def;
    }
    auto s = n->as_string();
    if (!s) fail(path, "", "expected a string");
    return s->get();
  }

  std::vector<std::string> strings(const toml::table& t, const std::string& key, const std::string& path) const {
    std::vector<std::string> out;
    const toml::node* n = t.get(key);
    if (!n) return out;
    auto arr = n->as_array();
    if (!arr) fail(path, "", "expected an array of strings");
    for (const auto& el : *arr) {
      auto s = el.as_string();
      if (!s) fail(path, "", "expected an array of strings");
      out.push_back(s->get());
    }
    return out;
  }

  std::optional<double> number(const toml::table& t, const std::string& key, const std::string& path) const {
    const toml::node* n = t.get(key);
    if (!n) return std::nullopt;
    const auto v = io::toml_number(*n);
    if (!v) fail(path, "", "expected a number");
    if (!std::isfinite(*v)) fail(path, "", "must be finite");
    return v;
  }

  bool boolean(const toml::table& t, const std::string& key, const std::string& path, bool def) const {
    const toml::node* n = t.get(key);
    if (!n) return def;
    auto b = n->as_boolean();
    if (!b) fail(path, "", "expected a boolean (true or false)");
    return b->get();
  }

  const toml::table* table(const toml::table& t, const std::string& key, const std::string& path) const {
    const toml::node* n = t.get(key);
    if (!n) return nullptr;
    if (!n->is_table()) fail(path, "", "expected a table");
    return n->as_table();
  }

  std::vector<const toml::table*> tables(const toml::table& t, const std::string& key, const std::string& path) const {
    std::vector<const toml::table*> out;
    const toml::node* n = t.get(key);
    if (!n) return out;
    auto arr = n->as_array();
    if (!arr) fail(path, "", "expected an array of tables ([[" + path + "]])");
    for (const auto& el : *arr) {
      if (!el.is_table()) fail(path, "", "expected an array of tables ([[" + path + "]])");
      out.push_back(el.as_table());
    }
    return out;
  }

  void known(const toml::table& t, const std::string& where, const std::vector<std::string>& keys) const {
    for (const auto& [k, v] : t) {
      const std::string key(k.str());
      if (std::find(keys.begin(), keys.end(), key) == keys.end()) {
        const std::string near = io::nearest(key, keys);
        fail(where.empty() ? key : where + "." + key, "",
             "unknown key" + (near.empty() ? std::string() : "; did you mean \"" + near + "\"?"));
      }
    }
  }

  void check_solvers(const std::vector<std::string>& s, const std::string& path) const {
    for (const auto& v : s)
      if (std::find(kSuiteSolvers.begin(), kSuiteSolvers.end(), v) == kSuiteSolvers.end())
        fail(path, v, "unknown rod solver (known: reference, mpm, mol)");
  }
};

fs::path resolve_case(const std::string& suite_path, const std::string& case_file) {
  const fs::path p(case_file);
  if (p.is_absolute()) return p;
  const fs::path dir = fs::path(suite_path).parent_path();
  for (const fs::path& base : {dir, dir.parent_path(), fs::current_path(), io::source_dir()}) {
    std::error_code ec;
    if (fs::exists(base / p, ec)) return base / p;
  }
  return p;
}


void read_resolution(const SuiteReader& rd, const toml::table& root, Suite& s) {
  if (const auto* res = rd.table(root, "resolution", "resolution")) {
    rd.known(*res, "resolution", {"default", "full"});
    if (const auto* d = rd.table(*res, "default", "resolution.default")) {
      rd.known(*d, "resolution.default", {"set"});
      s.default_set = rd.strings(*d, "set", "resolution.default.set");
    }
    if (const auto* f = rd.table(*res, "full", "resolution.full")) {
      rd.known(*f, "resolution.full", {"set"});
      s.full_set = rd.strings(*f, "set", "resolution.full.set");
    }
  }
  if (const auto* sol = rd.table(root, "solver", "solver")) {
    rd.known(*sol, "solver", kSuiteSolvers);
    for (const auto& name : kSuiteSolvers)
      if (const auto* t = rd.table(*sol, name, "solver." + name)) {
        rd.known(*t, "solver." + name, {"set"});
        s.solver_set[name] = rd.strings(*t, "set", "solver." + name + ".set");
      }
  }
}

void read_tolerances(const SuiteReader& rd, const toml::table& root, SuiteTolerances& tol) {
  const auto* t = rd.table(root, "tolerance", "tolerance");
  if (!t) return;
  rd.known(*t, "tolerance",
           {"exact_speed", "exact_reflection", "methods", "solvers_full", "solvers_default", "min_jump_rel"});
  auto take = [&](const char* key, double& v) {
    if (auto x = rd.number(*t, key, std::string("tolerance.") + key)) {
      if (!(*x > 0 && *x < 1)) rd.fail(std::string("tolerance.") + key, fmt::format("{}", *x), "must be in (0, 1)");
      v = *x;
    }
  };
  take("exact_speed", tol.exact_speed);
  take("exact_reflection", tol.exact_reflection);
  take("methods", tol.methods);
  take("solvers_full", tol.solvers_full);
  take("solvers_default", tol.solvers_default);
  take("min_jump_rel", tol.min_jump_rel);
}

PaperValue read_paper(const SuiteReader& rd, const toml::table& p, const std::string& where) {
  rd.known(p, where + ".paper", {"quantity", "paper", "bekker", "eq", "note"});
  PaperValue pv;
  pv.quantity = rd.str(p, "quantity", where + ".paper.quantity", true);
  pv.paper = rd.number(p, "paper", where + ".paper.paper");
  pv.bekker = rd.number(p, "bekker", where + ".paper.bekker");
  pv.eq = rd.str(p, "eq", where + ".paper.eq", false);
  if (!pv.eq.empty() && pv.eq != "72b" && pv.eq != "74") rd.fail(where + ".paper.eq", pv.eq, "expected \"72b\" or \"74\"");
  pv.note = rd.str(p, "note", where + ".paper.note", false);
  return pv;
}

SuiteScene read_scene(const SuiteReader& rd, const toml::table& t, std::set<std::string>& names) {
  SuiteScene sc;
  sc.name = rd.str(t, "name", "scene.name", true);
  const std::string where = "scene." + sc.name;
  rd.known(t, where, {"name", "case", "figure", "exact", "solvers", "set", "full_set", "paper"});
  if (sc.name.empty() || sc.name.find_first_of("/\\ ") != std::string::npos)
    rd.fail(where + ".name", sc.name, "must be a non-empty name without '/', '\\' or spaces");
  if (!names.insert(sc.name).second) rd.fail(where + ".name", sc.name, "two scenes have this name");
  sc.case_file = rd.str(t, "case", where + ".case", true);
  const fs::path cf = resolve_case(rd.file, sc.case_file);
  std::error_code ec;
  if (!fs::exists(cf, ec)) rd.fail(where + ".case", sc.case_file, "no such case file");
  sc.case_file = cf.string();
  sc.figure = rd.str(t, "figure", where + ".figure", false);
  sc.exact = rd.boolean(t, "exact", where + ".exact", false);
  sc.solvers = rd.strings(t, "solvers", where + ".solvers");
  rd.check_solvers(sc.solvers, where + ".solvers");
  sc.set = rd.strings(t, "set", where + ".set");
  sc.full_set = rd.strings(t, "full_set", where + ".full_set");
  for (const auto* p : rd.tables(t, "paper", where + ".paper")) sc.paper.push_back(read_paper(rd, *p, where));
  return sc;
}

SuiteRatio read_ratio(const SuiteReader& rd, const toml::table& t, const std::set<std::string>& names) {
  rd.known(t, "ratio", {"quantity", "numerator", "denominator", "paper", "note"});
  SuiteRatio r;
  r.quantity = rd.str(t, "quantity", "ratio.quantity", true);
  for (const char* side : {"numerator", "denominator"}) {
    const auto* st = rd.table(t, side, std::string("ratio.") + side);
    if (!st) rd.fail(std::string("ratio.") + side, "", "missing required table {scene = ..., wave = ...}");
    rd.known(*st, std::string("ratio.") + side, {"scene", "wave"});
    const std::string sc = rd.str(*st, "scene", std::string("ratio.") + side + ".scene", true);
    const std::string w = rd.str(*st, "wave", std::string("ratio.") + side + ".wave", true);
    if (!names.count(sc)) rd.fail(std::string("ratio.") + side + ".scene", sc, "no such scene in the suite");
    (std::string(side) == "numerator" ? r.num_scene : r.den_scene) = sc;
    (std::string(side) == "numerator" ? r.num_wave : r.den_wave) = w;
  }
  r.paper = rd.number(t, "paper", "ratio.paper");
  r.note = rd.str(t, "note", "ratio.note", false);
  return r;
}

SuiteFigure read_figure(const SuiteReader& rd, const toml::table& t, const std::set<std::string>& names) {
  rd.known(t, "figure", {"name", "title", "scenes", "times_ms"});
  SuiteFigure f;
  f.name = rd.str(t, "name", "figure.name", true);
  f.title = rd.str(t, "title", "figure.title", false, f.name);
  f.scenes = rd.strings(t, "scenes", "figure.scenes");
  for (const auto& sc : f.scenes)
    if (!names.count(sc)) rd.fail("figure." + f.name + ".scenes", sc, "no such scene in the suite");
  f.times_ms = rd.numbers(t, "times_ms", "figure." + f.name + ".times_ms");
  return f;
}

}  // namespace

Suite load_suite(const std::string& path) {
  SuiteReader rd{path};
  Suite s;
  s.path = path;
  const auto text = io::read_text_file(path);
  if (!text) throw InputError(path, "suite", path, "cannot read the suite file");
  s.text = *text;
  const toml::table root = io::parse_toml(s.text, path);
  rd.known(root, "", {"title", "solvers", "set", "resolution", "solver", "tolerance", "scene", "ratio", "figure"});
  s.title = rd.str(root, "title", "title", false, "smawave validation suite");
  s.solvers = rd.strings(root, "solvers", "solvers");
  if (s.solvers.empty()) s.solvers = kSuiteSolvers;
  rd.check_solvers(s.solvers, "solvers");
  s.set = rd.strings(root, "set", "set");
  read_resolution(rd, root, s);
  read_tolerances(rd, root, s.tol);
  std::set<std::string> names;
  for (const auto* t : rd.tables(root, "scene", "scene")) s.scenes.push_back(read_scene(rd, *t, names));
  if (s.scenes.empty()) rd.fail("scene", "", "the suite lists no [[scene]]");
  for (const auto* t : rd.tables(root, "ratio", "ratio")) s.ratios.push_back(read_ratio(rd, *t, names));
  for (const auto* t : rd.tables(root, "figure", "figure")) s.figures.push_back(read_figure(rd, *t, names));
  return s;
}

namespace detail {

std::vector<Job> plan_jobs(const Suite& suite, const ValidateOptions& opt) {
  std::vector<Job> jobs;
  for (const auto& sc : suite.scenes) {
    const auto& solvers = sc.solvers.empty() ? suite.solvers : sc.solvers;
    for (const auto& solver : solvers) {
      if (std::find(suite.solvers.begin(), suite.solvers.end(), solver) == suite.solvers.end()) continue;
      std::vector<std::string> sets = suite.set;
      const auto& res = opt.full ? suite.full_set : suite.default_set;
      sets.insert(sets.end(), res.begin(), res.end());
      if (auto it = suite.solver_set.find(solver); it != suite.solver_set.end())
        sets.insert(sets.end(), it->second.begin(), it->second.end());
      sets.insert(sets.end(), sc.set.begin(), sc.set.end());
      if (opt.full) sets.insert(sets.end(), sc.full_set.begin(), sc.full_set.end());
      sets.insert(sets.end(), opt.sets.begin(), opt.sets.end());
      Job j;
      j.scene = &sc;
      j.solver = solver;
      // The suite's and the command line's overrides are case-file text; the job's own values
      // are typed edits, applied last and checked at load with the rest.
      j.lc = io::load_case(sc.case_file, sets, [&solver](Scene& s) {
        s.solver.rod = parse_name<RodSolver>(solver, "solvers");
        s.output.plots = false;  // the suite draws its own figures
      });
      j.lc.scene.name = sc.name;
      jobs.push_back(std::move(j));
    }
  }
  return jobs;
}

}  // namespace detail

}  // namespace smawave::workflows
