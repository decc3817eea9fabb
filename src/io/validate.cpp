// The validation suite: read the suite, run every (scene, solver) job in parallel threads,
// measure every wave two ways, build the error table, write errors.csv, report.md, report.tex,
// suite.json and the figures. See include/smawave/io/validate.hpp and docs/validation.md.
#include "smawave/io/validate.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <fstream>
#include <limits>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <thread>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <toml++/toml.h>

#include "smawave/analysis/fronts.hpp"
#include "smawave/config/toml.hpp"
#include "smawave/core/error.hpp"
#include "smawave/core/task_pool.hpp"
#include "smawave/core/text.hpp"
#include "smawave/reference/reference.hpp"
#include "smawave/core/units.hpp"
#include "smawave/io/commands.hpp"
#include "smawave/io/workflows.hpp"
#include "smawave/rod/run.hpp"

namespace smawave::io {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// The suite's solvers, from the rod solver registry: the exact reference first, then the others.
const std::vector<std::string> kSolvers = [] {
  std::vector<std::string> v{name_of(RodSolver::reference)};
  for (const auto& e : rod_solvers())
    if (e.id != RodSolver::reference) v.emplace_back(e.name);
  return v;
}();

// Suite reading ------------------------------------------------------------------------------

struct SuiteReader {
  std::string file;

  [[noreturn]] void fail(const std::string& key, const std::string& value, const std::string& why) const {
    throw InputError(file, key, value, why);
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
    if (auto i = n->as_integer()) return static_cast<double>(i->get());
    if (auto f = n->as_floating_point()) {
      if (!std::isfinite(f->get())) fail(path, "", "must be finite");
      return f->get();
    }
    fail(path, "", "expected a number");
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
        const std::string near = nearest(key, keys);
        fail(where.empty() ? key : where + "." + key, "",
             "unknown key" + (near.empty() ? std::string() : "; did you mean \"" + near + "\"?"));
      }
    }
  }

  void check_solvers(const std::vector<std::string>& s, const std::string& path) const {
    for (const auto& v : s)
      if (std::find(kSolvers.begin(), kSolvers.end(), v) == kSolvers.end())
        fail(path, v, "unknown rod solver (known: reference, mpm, mol)");
  }
};

fs::path resolve_case(const std::string& suite_path, const std::string& case_file) {
  const fs::path p(case_file);
  if (p.is_absolute()) return p;
  const fs::path dir = fs::path(suite_path).parent_path();
  for (const fs::path& base : {dir, dir.parent_path(), fs::current_path(), source_dir()}) {
    std::error_code ec;
    if (fs::exists(base / p, ec)) return base / p;
  }
  return p;
}

}  // namespace

Suite load_suite(const std::string& path) {
  SuiteReader rd{path};
  std::ifstream in(path);
  if (!in) throw InputError(path, "suite", path, "cannot read the suite file");
  std::stringstream ss;
  ss << in.rdbuf();
  Suite s;
  s.path = path;
  s.text = ss.str();
  toml::table root = config::parse_toml(s.text, path);
  rd.known(root, "", {"title", "solvers", "set", "resolution", "solver", "tolerance", "scene", "ratio", "figure"});
  s.title = rd.str(root, "title", "title", false, "smawave validation suite");
  s.solvers = rd.strings(root, "solvers", "solvers");
  if (s.solvers.empty()) s.solvers = kSolvers;
  rd.check_solvers(s.solvers, "solvers");
  s.set = rd.strings(root, "set", "set");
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
    rd.known(*sol, "solver", kSolvers);
    for (const auto& name : kSolvers)
      if (const auto* t = rd.table(*sol, name, "solver." + name)) {
        rd.known(*t, "solver." + name, {"set"});
        s.solver_set[name] = rd.strings(*t, "set", "solver." + name + ".set");
      }
  }
  if (const auto* tol = rd.table(root, "tolerance", "tolerance")) {
    rd.known(*tol, "tolerance",
             {"exact_speed", "exact_reflection", "methods", "solvers_full", "solvers_default", "min_jump_rel"});
    auto take = [&](const char* key, double& v) {
      if (auto x = rd.number(*tol, key, std::string("tolerance.") + key)) {
        if (!(*x > 0 && *x < 1)) rd.fail(std::string("tolerance.") + key, fmt::format("{}", *x), "must be in (0, 1)");
        v = *x;
      }
    };
    take("exact_speed", s.tol.exact_speed);
    take("exact_reflection", s.tol.exact_reflection);
    take("methods", s.tol.methods);
    take("solvers_full", s.tol.solvers_full);
    take("solvers_default", s.tol.solvers_default);
    take("min_jump_rel", s.tol.min_jump_rel);
  }
  std::set<std::string> names;
  for (const auto* t : rd.tables(root, "scene", "scene")) {
    SuiteScene sc;
    sc.name = rd.str(*t, "name", "scene.name", true);
    const std::string where = "scene." + sc.name;
    rd.known(*t, where, {"name", "case", "figure", "exact", "solvers", "set", "full_set", "paper"});
    if (sc.name.empty() || sc.name.find_first_of("/\\ ") != std::string::npos)
      rd.fail(where + ".name", sc.name, "must be a non-empty name without '/', '\\' or spaces");
    if (!names.insert(sc.name).second) rd.fail(where + ".name", sc.name, "two scenes have this name");
    sc.case_file = rd.str(*t, "case", where + ".case", true);
    const fs::path cf = resolve_case(path, sc.case_file);
    std::error_code ec;
    if (!fs::exists(cf, ec)) rd.fail(where + ".case", sc.case_file, "no such case file");
    sc.case_file = cf.string();
    sc.figure = rd.str(*t, "figure", where + ".figure", false);
    sc.exact = rd.boolean(*t, "exact", where + ".exact", false);
    sc.solvers = rd.strings(*t, "solvers", where + ".solvers");
    rd.check_solvers(sc.solvers, where + ".solvers");
    sc.set = rd.strings(*t, "set", where + ".set");
    sc.full_set = rd.strings(*t, "full_set", where + ".full_set");
    for (const auto* p : rd.tables(*t, "paper", where + ".paper")) {
      rd.known(*p, where + ".paper", {"quantity", "paper", "bekker", "eq", "note"});
      PaperValue pv;
      pv.quantity = rd.str(*p, "quantity", where + ".paper.quantity", true);
      pv.paper = rd.number(*p, "paper", where + ".paper.paper");
      pv.bekker = rd.number(*p, "bekker", where + ".paper.bekker");
      pv.eq = rd.str(*p, "eq", where + ".paper.eq", false);
      if (!pv.eq.empty() && pv.eq != "72b" && pv.eq != "74")
        rd.fail(where + ".paper.eq", pv.eq, "expected \"72b\" or \"74\"");
      pv.note = rd.str(*p, "note", where + ".paper.note", false);
      sc.paper.push_back(pv);
    }
    s.scenes.push_back(std::move(sc));
  }
  if (s.scenes.empty()) rd.fail("scene", "", "the suite lists no [[scene]]");
  for (const auto* t : rd.tables(root, "ratio", "ratio")) {
    rd.known(*t, "ratio", {"quantity", "numerator", "denominator", "paper", "note"});
    SuiteRatio r;
    r.quantity = rd.str(*t, "quantity", "ratio.quantity", true);
    for (const char* side : {"numerator", "denominator"}) {
      const auto* st = rd.table(*t, side, std::string("ratio.") + side);
      if (!st) rd.fail(std::string("ratio.") + side, "", "missing required table {scene = ..., wave = ...}");
      rd.known(*st, std::string("ratio.") + side, {"scene", "wave"});
      const std::string sc = rd.str(*st, "scene", std::string("ratio.") + side + ".scene", true);
      const std::string w = rd.str(*st, "wave", std::string("ratio.") + side + ".wave", true);
      if (!names.count(sc)) rd.fail(std::string("ratio.") + side + ".scene", sc, "no such scene in the suite");
      (std::string(side) == "numerator" ? r.num_scene : r.den_scene) = sc;
      (std::string(side) == "numerator" ? r.num_wave : r.den_wave) = w;
    }
    r.paper = rd.number(*t, "paper", "ratio.paper");
    r.note = rd.str(*t, "note", "ratio.note", false);
    s.ratios.push_back(r);
  }
  for (const auto* t : rd.tables(root, "figure", "figure")) {
    rd.known(*t, "figure", {"name", "title", "scenes", "times_ms"});
    SuiteFigure f;
    f.name = rd.str(*t, "name", "figure.name", true);
    f.title = rd.str(*t, "title", "figure.title", false, f.name);
    f.scenes = rd.strings(*t, "scenes", "figure.scenes");
    for (const auto& sc : f.scenes)
      if (!names.count(sc)) rd.fail("figure." + f.name + ".scenes", sc, "no such scene in the suite");
    if (const toml::node* n = t->get("times_ms")) {
      auto arr = n->as_array();
      if (!arr) rd.fail("figure." + f.name + ".times_ms", "", "expected an array of numbers");
      for (const auto& el : *arr) {
        if (auto i = el.as_integer()) f.times_ms.push_back(static_cast<double>(i->get()));
        else if (auto x = el.as_floating_point()) f.times_ms.push_back(x->get());
        else rd.fail("figure." + f.name + ".times_ms", "", "expected an array of numbers");
      }
    }
    s.figures.push_back(f);
  }
  return s;
}

// Measuring --------------------------------------------------------------------------------

namespace {

bool is_reflected(const Wave& w) { return w.kind.rfind("reflected_", 0) == 0; }

double rel(double v, double ref) { return ref != 0.0 ? (v - ref) / std::abs(ref) : 0.0; }

// The waves that become rows: a jump of at least min_jump_rel of the peak, born early enough and
// living long enough to be measured.
bool significant(const Wave& w, double peak, double end_time, double min_jump_rel) {
  if (std::abs(w.stress_behind - w.stress_ahead) < min_jump_rel * peak) return false;
  if (w.born_t > 0.9 * end_time) return false;
  if (w.died_t && *w.died_t - w.born_t < 0.05 * end_time) return false;
  return w.speed > 0;
}

}  // namespace

int match_wave(const Wave& key, const std::vector<Wave>& measured, std::vector<bool>& used, double peak,
               double length, double end_time) {
  int best = -1;
  double best_cost = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < measured.size(); ++i) {
    if (used[i]) continue;
    const Wave& m = measured[i];
    if (is_reflected(m) != is_reflected(key)) continue;
    const double dlev = (std::abs(m.stress_ahead - key.stress_ahead) + std::abs(m.stress_behind - key.stress_behind)) / peak;
    if (dlev > 0.25) continue;
    const double cost = dlev + std::abs(m.born_t - key.born_t) / end_time + std::abs(m.born_x - key.born_x) / length +
                        (m.kind == key.kind ? 0.0 : 0.3);
    if (cost < best_cost && cost < 1.0) {
      best_cost = cost;
      best = static_cast<int>(i);
    }
  }
  if (best >= 0) used[static_cast<std::size_t>(best)] = true;
  return best;
}

namespace {

struct SceneJobs {
  const SuiteScene* scene = nullptr;
  std::map<std::string, const JobResult*> by_solver;
  const JobResult* get(const std::string& s) const {
    auto it = by_solver.find(s);
    return it == by_solver.end() ? nullptr : it->second;
  }
  bool ok(const std::string& s) const {
    const JobResult* j = get(s);
    return j && j->status == "ok";
  }
};

std::string pct(double v) { return fmt::format("{:.0f}%", 100 * v); }

// Pass when every value that should be there is within tol of its target; a missing value
// (failed solver, wave not found) fails the band.
struct BandCheck {
  bool any = false, ok = true;
  std::vector<std::string> why;
  void take(const std::string& who, const std::optional<double>& relv, double tol, const std::string& missing) {
    any = true;
    if (!relv) {
      ok = false;
      why.push_back(who + ": " + missing);
    } else if (std::abs(*relv) > tol) {
      ok = false;
      why.push_back(fmt::format("{} off by {:.2f}%", who, 100 * *relv));
    }
  }
};

std::string join(const std::vector<std::string>& v, const std::string& sep) {
  std::string out;
  for (const auto& s : v) out += (out.empty() ? "" : sep) + s;
  return out;
}

const PaperValue* paper_of(const SuiteScene& sc, const std::string& quantity) {
  for (const auto& p : sc.paper)
    if (p.quantity == quantity) return &p;
  return nullptr;
}

}  // namespace

std::vector<ErrorRow> build_rows(const Suite& suite, const std::vector<JobResult>& jobs, bool full) {
  std::vector<ErrorRow> rows;
  const auto& tol = suite.tol;
  for (const auto& sc : suite.scenes) {
    SceneJobs sj;
    sj.scene = &sc;
    for (const auto& j : jobs)
      if (j.scene == sc.name) sj.by_solver[j.solver] = &j;
    if (sj.by_solver.empty()) continue;
    // The key table: the reference's waves, else those of the first solver that ran.
    std::string key_solver;
    for (const auto& s : {"reference", "mol", "mpm"})
      if (sj.ok(s)) {
        key_solver = s;
        break;
      }
    if (key_solver.empty()) {
      ErrorRow r;
      r.scene = sc.name;
      r.quantity = "run";
      std::vector<std::string> msgs;
      for (const auto& [s, j] : sj.by_solver) msgs.push_back(s + ": " + j->status + " (" + j->message + ")");
      r.note = "no solver ran: " + join(msgs, "; ");
      r.band = "every solver runs";
      r.pass = false;
      rows.push_back(r);
      continue;
    }
    const JobResult& kj = *sj.get(key_solver);
    // Scene facts from the key job: the length and end time are the same for every solver.
    double L = 1.0, T = 1.0, peak = 1.0;
    if (!kj.result.xt.x.empty()) L = std::max(kj.result.xt.x.back(), 1e-9);
    if (!kj.result.xt.t.empty()) T = std::max(kj.result.xt.t.back(), 1e-12);
    peak = 0;
    for (double v : kj.result.xt.stress) peak = std::max(peak, std::abs(v));
    if (!(peak > 0)) peak = 1.0;
    // Matched waves: solver -> key index -> measured index.
    std::vector<std::size_t> keys;
    for (std::size_t i = 0; i < kj.result.waves.size(); ++i)
      if (significant(kj.result.waves[i], peak, T, tol.min_jump_rel)) keys.push_back(i);
    std::map<std::string, std::vector<int>> match;
    for (const auto& s : kSolvers) {
      if (!sj.ok(s)) continue;
      const auto& waves = sj.get(s)->result.waves;
      std::vector<bool> used(waves.size(), false);
      std::vector<int> m(keys.size(), -1);
      if (s == key_solver) {
        for (std::size_t k = 0; k < keys.size(); ++k) m[k] = static_cast<int>(keys[k]);
      } else {
        for (std::size_t k = 0; k < keys.size(); ++k)
          m[k] = match_wave(kj.result.waves[keys[k]], waves, used, peak, L, T);
      }
      match[s] = m;
    }
    auto wave_of = [&](const std::string& s, std::size_t k) -> const Wave* {
      auto it = match.find(s);
      if (it == match.end() || it->second[k] < 0) return nullptr;
      return &sj.get(s)->result.waves[static_cast<std::size_t>(it->second[k])];
    };
    auto xcorr_of = [&](const std::string& s, std::size_t k) -> const GaugeSpeed* {
      auto it = match.find(s);
      if (it == match.end() || it->second[k] < 0) return nullptr;
      const auto& xc = sj.get(s)->xcorr;
      const auto idx = static_cast<std::size_t>(it->second[k]);
      return idx < xc.size() ? &xc[idx] : nullptr;
    };
    auto in_suite = [&](const std::string& s) { return sj.by_solver.count(s) > 0; };
    auto status_note = [&](const std::string& s) {
      const JobResult* j = sj.get(s);
      if (!j) return std::string();
      if (j->status == "ok") return s + ": wave not found";
      return s + " " + j->status;
    };
    // Fill the value columns and the band of one row from per-solver values.
    auto finish_row = [&](ErrorRow& r, const std::map<std::string, std::optional<double>>& v, double exact_tol,
                          const std::string& what) {
      auto get = [&](const std::string& s) -> std::optional<double> {
        auto it = v.find(s);
        return it == v.end() ? std::nullopt : it->second;
      };
      r.reference = get("reference");
      r.mpm = get("mpm");
      r.mol = get("mol");
      r.rel_to = "reference";
      if (r.reference && r.mpm) r.mpm_rel = rel(*r.mpm, *r.reference);
      if (r.reference && r.mol) r.mol_rel = rel(*r.mol, *r.reference);
      if (r.mpm && r.mol) r.mpm_mol_rel = rel(*r.mpm, *r.mol);
      std::vector<std::string> notes;
      for (const auto& s : kSolvers)
        if (in_suite(s) && !get(s)) notes.push_back(status_note(s));
      BandCheck b;
      auto missing = [&](const std::string& s) { return get(s) ? std::string() : std::string("missing"); };
      if (sc.exact && in_suite("reference")) {
        r.band = fmt::format("{} of mpm, mol within {} of the exact reference", what, pct(exact_tol));
        if (r.reference) {
          if (in_suite("mpm")) b.take("mpm", r.mpm_rel, exact_tol, missing("mpm"));
          if (in_suite("mol")) b.take("mol", r.mol_rel, exact_tol, missing("mol"));
        } else {
          b.take("reference", std::nullopt, exact_tol, "missing");
        }
      } else if (in_suite("mpm") && in_suite("mol")) {
        const double t = full ? tol.solvers_full : tol.solvers_default;
        r.band = fmt::format("{} of mpm within {} of mol ({} resolution)", what, pct(t), full ? "full" : "default");
        b.take("mpm - mol", r.mpm_mol_rel, t, "a value is missing");
      }
      if (b.any) r.pass = b.ok;
      for (auto& w : b.why)
        if (w.find(": missing") == std::string::npos && w.find("is missing") == std::string::npos) notes.push_back(w);
      if (!r.note.empty()) notes.insert(notes.begin(), r.note);
      r.note = join(notes, "; ");
    };

    // Wave speeds, one row per key wave; repeated kinds are numbered.
    std::map<std::string, int> seen;
    std::vector<std::string> quantities(keys.size());
    for (std::size_t k = 0; k < keys.size(); ++k) {
      const Wave& kw = kj.result.waves[keys[k]];
      const int nth = ++seen[kw.kind];
      quantities[k] = "speed " + kw.kind + (nth > 1 ? fmt::format(" #{}", nth) : "");
    }
    for (std::size_t k = 0; k < keys.size(); ++k) {
      const Wave& kw = kj.result.waves[keys[k]];
      ErrorRow r;
      r.scene = sc.name;
      r.quantity = quantities[k];
      r.unit = "m/s";
      std::map<std::string, std::optional<double>> v;
      std::vector<std::string> by_level;
      const double mid = 0.5 * (kw.stress_ahead + kw.stress_behind);
      // When a solver's front tracker finds no plateau-bounded front for this wave (a fan, or a
      // viscous front whose relaxation tail leaves no plateau behind it), every solver but the
      // exact reference is measured the same other way: the speed of the key wave's mid level.
      bool level_all = false;
      for (const auto& s : kSolvers)
        if (s != key_solver && sj.ok(s) && !wave_of(s, k)) level_all = true;
      for (const auto& s : kSolvers) {
        const Wave* w = wave_of(s, k);
        if (w && (!level_all || s == key_solver)) {
          v[s] = w->speed;
        } else if (sj.ok(s)) {
          const double t1 = kw.died_t ? *kw.died_t : T;
          const double vel = is_reflected(kw) ? kw.speed : -kw.speed;
          if (auto lt = track_level(sj.get(s)->result.xt, mid, kw.born_x, kw.born_t, vel, t1)) {
            v[s] = lt->speed;
            by_level.push_back(s);
          }
        }
      }
      if (key_solver != "reference") r.note = "no reference: waves keyed on " + key_solver;
      if (kw.speed_leading > 0 && kw.speed_trailing > 0 && std::abs(kw.speed_leading - kw.speed_trailing) > 1e-6 * kw.speed)
        r.note = fmt::format("reference fan {:.0f}..{:.0f} m/s (mean shown)", kw.speed_trailing, kw.speed_leading);
      r.note += (r.note.empty() ? "" : "; ") + fmt::format("{:.0f} -> {:.0f} MPa", units::Pa_to_MPa(kw.stress_ahead),
                                                            units::Pa_to_MPa(kw.stress_behind));
      if (!by_level.empty())
        r.note += fmt::format("; {}: no front bounded by plateaus, speed of the {:.0f} MPa level crossing",
                              join(by_level, ", "), units::Pa_to_MPa(mid));
      if (const PaperValue* p = paper_of(sc, r.quantity)) {
        r.paper = p->paper;
        r.bekker = p->bekker;
        if (!p->note.empty()) r.note += "; " + p->note;
      }
      for (const auto& s : kSolvers)  // a speed that cannot be right is marked (analysis::flag_unresolved)
        if (const Wave* w = wave_of(s, k); w && !w->resolved && (!level_all || s == key_solver))
          r.note += fmt::format("; {} UNRESOLVED: {}", s, w->unresolved_reason);
      finish_row(r, v, tol.exact_speed, "speed");
      rows.push_back(r);
    }
    // Overtaking: key waves that die inside the rod (not at an end).
    for (std::size_t k = 0; k < keys.size(); ++k) {
      const Wave& kw = kj.result.waves[keys[k]];
      if (!kw.died_t || !kw.died_x || *kw.died_x < 0.01 * L || *kw.died_x > 0.99 * L) continue;
      ErrorRow r;
      r.scene = sc.name;
      r.quantity = "overtaking time " + quantities[k].substr(6);
      r.unit = "ms";
      std::map<std::string, std::optional<double>> v;
      for (const auto& s : kSolvers)
        if (const Wave* w = wave_of(s, k); w && w->died_t) v[s] = units::s_to_ms(*w->died_t);
      if (const PaperValue* p = paper_of(sc, r.quantity)) {
        r.paper = p->paper;
        r.bekker = p->bekker;
        r.note = p->note;
      }
      r.note += (r.note.empty() ? "" : "; ") + fmt::format("reference: overtaken at x = {:.3f} m", *kw.died_x);
      finish_row(r, v, tol.exact_speed, "time");
      rows.push_back(r);
    }
    // Reflection at the fixed end.
    if (kj.result.reflection.present) {
      ErrorRow r;
      r.scene = sc.name;
      r.quantity = "reflected increment";
      r.unit = "MPa";
      std::map<std::string, std::optional<double>> v;
      for (const auto& s : kSolvers)
        if (sj.ok(s) && sj.get(s)->result.reflection.present)
          v[s] = units::Pa_to_MPa(sj.get(s)->result.reflection.reflected_increment);
      const Reflection& kr = kj.result.reflection;
      r.note = fmt::format("incident {:.1f} MPa; eq. (72b) {:.1f} MPa, eq. (74) {:.1f} MPa ({})",
                           units::Pa_to_MPa(kr.incident), units::Pa_to_MPa(kr.eq72b), units::Pa_to_MPa(kr.eq74),
                           key_solver);
      if (const PaperValue* p = paper_of(sc, r.quantity)) {
        if (p->eq == "72b") r.paper = units::Pa_to_MPa(kr.eq72b);
        else if (p->eq == "74") r.paper = units::Pa_to_MPa(kr.eq74);
        else r.paper = p->paper;
        if (!p->eq.empty()) r.note += "; paper column: eq. (" + p->eq + ")";
        if (!p->note.empty()) r.note += "; " + p->note;
      }
      finish_row(r, v, tol.exact_reflection, "increment");
      rows.push_back(r);
    }
    // The two measuring methods: cross-correlation of gauges against front tracking.
    for (std::size_t k = 0; k < keys.size(); ++k) {
      ErrorRow r;
      r.scene = sc.name;
      r.quantity = quantities[k] + " (xcorr vs fronts)";
      r.unit = "m/s";
      r.rel_to = "fronts";
      r.band = fmt::format("gauge cross-correlation within {} of front tracking, each solver", pct(tol.methods));
      BandCheck b;
      std::vector<std::string> notes;
      for (const auto& s : kSolvers) {
        const Wave* w = wave_of(s, k);
        const GaugeSpeed* g = xcorr_of(s, k);
        if (!w || !g) continue;
        if (!g->ok) {
          notes.push_back(s + ": " + g->why);
          continue;
        }
        // Front tracking over the same window as the gauges (from the passage at the first gauge
        // to that at the second): a wave whose speed changes in its life (the Fig. 10 composite
        // slows as it absorbs the transformation fan) has a different mean speed over its whole
        // track. The exact reference keeps its exact speed.
        double fronts = w->speed;
        if (s != "reference") {
          const double t_a = w->born_t + std::abs(g->x_first - w->born_x) / w->speed;
          const double vel = is_reflected(*w) ? w->speed : -w->speed;
          FrontOptions steep;
          steep.level_smooth_frac = 0.0025;
          if (auto lt = track_level(sj.get(s)->result.xt, 0.5 * (w->stress_ahead + w->stress_behind), g->x_first, t_a,
                                    vel, t_a + g->shift, steep))
            fronts = lt->speed;
        }
        const double e = rel(g->speed, fronts);
        if (s == "reference") {
          r.reference = g->speed;
          r.reference_rel = e;
        } else if (s == "mpm") {
          r.mpm = g->speed;
          r.mpm_rel = e;
        } else {
          r.mol = g->speed;
          r.mol_rel = e;
        }
        // A reference fan has no single speed: its table speed is the jump-weighted mean over
        // its characteristics, the cross-correlation follows its steepest part; the two are not
        // two measurements of one number, so no band (a fan of MPM or MOL is judged: there the
        // front tracker did find a front).
        const bool ref_fan = s == "reference" && w->speed_leading > 0 && w->speed_trailing > 0 &&
                             w->speed_leading > 1.05 * w->speed_trailing;
        if (ref_fan)
          notes.push_back(fmt::format("reference: a fan ({:.0f}..{:.0f} m/s), no band", w->speed_trailing,
                                      w->speed_leading));
        else
          b.take(s, e, tol.methods, "");
        notes.push_back(fmt::format("{}: gauges {:.3g} -> {:.3g} m", s, g->x_first, g->x_second));
      }
      if (r.mpm && r.mol) r.mpm_mol_rel = rel(*r.mpm, *r.mol);
      if (b.any) r.pass = b.ok;
      for (auto& w : b.why) notes.push_back(w);
      r.note = join(notes, "; ");
      rows.push_back(r);
    }
  }
  // Cross-scene ratios, from the speed rows.
  for (const auto& ra : suite.ratios) {
    auto find = [&](const std::string& scene, const std::string& wave) -> const ErrorRow* {
      for (const auto& r : rows)
        if (r.scene == scene && r.quantity == "speed " + wave) return &r;
      return nullptr;
    };
    const ErrorRow* a = find(ra.num_scene, ra.num_wave);
    const ErrorRow* b = find(ra.den_scene, ra.den_wave);
    ErrorRow r;
    r.scene = ra.num_scene + "/" + ra.den_scene;
    r.quantity = ra.quantity;
    r.unit = "-";
    r.paper = ra.paper;
    r.note = ra.note;
    auto ratio = [](const std::optional<double>& x, const std::optional<double>& y) -> std::optional<double> {
      if (x && y && *y != 0) return *x / *y;
      return std::nullopt;
    };
    if (a && b) {
      r.reference = ratio(a->reference, b->reference);
      r.mpm = ratio(a->mpm, b->mpm);
      r.mol = ratio(a->mol, b->mol);
      r.rel_to = "reference";
      if (r.reference && r.mpm) r.mpm_rel = rel(*r.mpm, *r.reference);
      if (r.reference && r.mol) r.mol_rel = rel(*r.mol, *r.reference);
      if (r.mpm && r.mol) r.mpm_mol_rel = rel(*r.mpm, *r.mol);
    } else {
      r.note += (r.note.empty() ? "" : "; ") + std::string("a wave of the ratio was not measured");
    }
    rows.push_back(r);
  }
  return rows;
}

// Writing ---------------------------------------------------------------------------------

namespace {


std::string num(const std::optional<double>& v, const char* f = "{:.6g}") {
  // + 0.0 turns -0.0 into 0 (docs/outputs.md)
  return v ? fmt::format(fmt::runtime(f), finite(*v, "validation table value") + 0.0) : std::string();
}

std::string pass_text(const std::optional<bool>& p) { return p ? (*p ? "yes" : "no") : ""; }

std::string pct_text(const std::optional<double>& v) { return v ? fmt::format("{:+.2f}%", 100 * *v) : ""; }

}  // namespace

void write_errors_csv(const fs::path& file, const std::vector<ErrorRow>& rows) {
  auto out = open_out(file);
  out << "scene,quantity,unit,reference,mpm,mpm_rel_error,mol,mol_rel_error,paper,bekker,band,pass,"
         "mpm_mol_rel_error,reference_rel_error,rel_to,note\n";
  for (const auto& r : rows)
    out << fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", csv_field(r.scene), csv_field(r.quantity),
                       csv_field(r.unit), num(r.reference), num(r.mpm), num(r.mpm_rel, "{:.4g}"), num(r.mol),
                       num(r.mol_rel, "{:.4g}"), num(r.paper), num(r.bekker), csv_field(r.band), pass_text(r.pass),
                       num(r.mpm_mol_rel, "{:.4g}"), num(r.reference_rel, "{:.4g}"), r.rel_to, csv_field(r.note));
}

void write_report_md(const fs::path& file, const Suite& suite, const ValidationReport& rep, bool full) {
  auto out = open_out(file);
  out << "# " << suite.title << "\n\n";
  out << fmt::format("smawave {} · suite `{}` · {} resolution · `{}` · {:.1f} s\n\n", version_string(), suite.path,
                     full ? "full" : "default", rep.command_line, rep.wall_s);
  int ok = 0;
  for (const auto& j : rep.jobs) ok += j.status == "ok";
  out << fmt::format("{} jobs, {} ran, {} did not. Bands: {} checked, {} failed.\n\n", rep.jobs.size(), ok,
                     rep.jobs.size() - static_cast<std::size_t>(ok), rep.bands_checked, rep.bands_failed);
  out << "## The reference per scene\n\n| scene | reference |\n|---|---|\n";
  std::vector<std::string> listed;
  for (const auto& j : rep.jobs)
    if (std::find(listed.begin(), listed.end(), j.scene) == listed.end()) {
      listed.push_back(j.scene);
      out << fmt::format("| {} | {} |\n", j.scene, j.reference);
    }
  out << "\n";
  out << "## Jobs\n\n| scene | solver | status | method | wall s | message |\n|---|---|---|---|---:|---|\n";
  for (const auto& j : rep.jobs)
    out << fmt::format("| {} | {} | {} | {} | {:.2f} | {} |\n", j.scene, j.solver, j.status, j.result.method, j.wall_s,
                       j.message);
  out << "\n## Errors\n\nRelative errors are against the reference (rows `(xcorr vs fronts)`: each solver's "
         "cross-correlation speed against its own front-tracking speed; the reference's against its exact speed).\n\n";
  out << "| scene | quantity | unit | reference | mpm | mpm err | mol | mol err | mpm-mol | paper | Bekker | band | pass | note |\n"
         "|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---|---|---|\n";
  for (const auto& r : rep.rows) {
    const auto ref = r.rel_to == "fronts" && r.reference ? num(r.reference, "{:.5g}") + " (" + pct_text(r.reference_rel) + ")"
                                                         : num(r.reference, "{:.5g}");
    out << fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n", r.scene, r.quantity,
                       r.unit, ref, num(r.mpm, "{:.5g}"), pct_text(r.mpm_rel), num(r.mol, "{:.5g}"), pct_text(r.mol_rel),
                       pct_text(r.mpm_mol_rel), num(r.paper, "{:.4g}"), num(r.bekker, "{:.4g}"), r.band,
                       r.pass ? (*r.pass ? "yes" : "**no**") : "", r.note);
  }
  std::vector<const ErrorRow*> failed;
  for (const auto& r : rep.rows)
    if (r.pass && !*r.pass) failed.push_back(&r);
  out << "\n## Failed bands\n\n";
  if (failed.empty()) out << "None.\n";
  for (const auto* r : failed) out << fmt::format("- {} {}: {} ({})\n", r->scene, r->quantity, r->band, r->note);
  out << "\n## Figures\n\n";
  for (const auto& f : suite.figures) out << fmt::format("- [{}]({}.png): {}\n", f.name, f.name, f.title);
  for (const auto& s : suite.scenes) out << fmt::format("- [{} x-t]({}_xt.png)\n", s.name, s.name);
  if (!rep.notes.empty()) {
    out << "\n## Notes\n\n";
    for (const auto& n : rep.notes) out << "- " << n << "\n";
  }
}

namespace {

std::string tex(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '_': out += "\\_"; break;
      case '%': out += "\\%"; break;
      case '&': out += "\\&"; break;
      case '#': out += "\\#"; break;
      case '$': out += "\\$"; break;
      case '^': out += "\\^{}"; break;
      case '~': out += "\\textasciitilde{}"; break;
      case '{': out += "\\{"; break;
      case '}': out += "\\}"; break;
      case '\\': out += "\\textbackslash{}"; break;
      default: out += c;
    }
  }
  return out;
}

}  // namespace

void write_report_tex(const fs::path& file, const std::vector<ErrorRow>& rows) {
  auto out = open_out(file);
  out << "% smawave validation: the error table (errors.csv). Needs \\usepackage{booktabs,longtable}.\n"
         "% Compile standalone with pdflatex report.tex, or \\input the longtable into a document.\n"
         "\\documentclass{article}\n\\usepackage[margin=1.5cm,landscape]{geometry}\n\\usepackage{booktabs,longtable}\n"
         "\\begin{document}\n\\small\n"
         "\\begin{longtable}{llrrrrrrrrl}\n\\toprule\n"
         "scene & quantity & unit & reference & MPM & err. & MOL & err. & paper & Bekker & pass\\\\\n\\midrule\n"
         "\\endhead\n";
  for (const auto& r : rows)
    out << fmt::format("{} & {} & {} & {} & {} & {} & {} & {} & {} & {} & {}\\\\\n", tex(r.scene), tex(r.quantity),
                       tex(r.unit), num(r.reference, "{:.5g}"), num(r.mpm, "{:.5g}"), tex(pct_text(r.mpm_rel)),
                       num(r.mol, "{:.5g}"), tex(pct_text(r.mol_rel)), num(r.paper, "{:.4g}"), num(r.bekker, "{:.4g}"),
                       pass_text(r.pass));
  out << "\\bottomrule\n\\end{longtable}\n\\end{document}\n";
}

// Running ---------------------------------------------------------------------------------

namespace {

struct Job {
  const SuiteScene* scene = nullptr;
  std::string solver;
  LoadedCase lc;
};


void run_job(const Job& job, const OutputStage* top, const RunInfo& info, JobResult& out) {
  const auto t0 = std::chrono::steady_clock::now();
  out.scene = job.scene->name;
  out.solver = job.solver;
  out.reference = reference_validity(job.lc.scene).why;
  out.resolved = job.lc.scene;
  try {
    std::optional<OutputStage> js;
    if (top) js.emplace(top->dir() / job.scene->name / job.solver);
    out.result = run(job.lc.scene);
    const Scene& s = job.lc.scene;
    out.xcorr.clear();
    for (const auto& w : out.result.waves)
      out.xcorr.push_back(wave_speed_from_gauges(out.result.gauges, w, s.rod.length, s.output.end_time));
    if (js) {
      write_run(job.lc, out.result, *js);
      RunInfo ri = info;
      ri.command = "validate";
      ri.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      write_manifest(js->file("manifest.json"), job.lc, ri);
      js->commit();
    }
    out.status = "ok";
    out.message = join(out.result.notes, "; ");
  } catch (const NotImplemented& e) {
    out.status = "unavailable";
    out.message = e.what();
  } catch (const SolverError& e) {
    out.status = "failed";
    out.message = std::string("solver failure: ") + e.what();
  } catch (const InputError& e) {
    out.status = "failed";
    out.message = std::string("the solver cannot run this scene: ") + e.what();
  } catch (const std::exception& e) {
    out.status = "failed";
    out.message = std::string("error: ") + e.what();
  } catch (...) {
    out.status = "failed";
    out.message = "unknown exception";
  }
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void write_suite_json(const fs::path& file, const Suite& suite, const std::vector<Job>& jobs,
                      const std::vector<JobResult>& res, bool full) {
  json j;
  j["title"] = suite.title;
  j["suite"] = suite.path;
  j["full"] = full;
  json figs = json::array();
  for (const auto& f : suite.figures)
    figs.push_back({{"name", f.name}, {"title", f.title}, {"scenes", f.scenes}, {"times_ms", f.times_ms}});
  j["figures"] = figs;
  json scenes = json::array();
  for (const auto& sc : suite.scenes) {
    json s{{"name", sc.name}, {"figure", sc.figure}, {"case", sc.case_file}, {"exact", sc.exact}};
    json solvers = json::array();
    std::string title;
    for (std::size_t i = 0; i < jobs.size(); ++i) {
      if (jobs[i].scene != &sc) continue;
      std::vector<double> times;
      for (double t : jobs[i].lc.scene.output.profile_times) times.push_back(units::s_to_ms(t));
      s["profile_times_ms"] = times;
      s["gauges_m"] = jobs[i].lc.scene.output.gauges;
      solvers.push_back({{"solver", res[i].solver},
                         {"status", res[i].status},
                         {"message", res[i].message},
                         {"method", res[i].result.method},
                         {"wall_s", res[i].wall_s},
                         {"dir", sc.name + "/" + res[i].solver}});
    }
    s["solvers"] = solvers;
    scenes.push_back(s);
  }
  j["scenes"] = scenes;
  write_json_file(file, j);
}

}  // namespace

ValidationReport run_validation(const Suite& suite, const ValidateOptions& opt, const OutputStage& stage) {
  return validate(suite, opt, &stage);
}

ValidationReport validate(const Suite& suite, const ValidateOptions& opt, const OutputStage* stage) {
  // Load every job's case first: bad input stops the suite before anything runs.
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
      sets.push_back("solver.rod=\"" + solver + "\"");
      sets.push_back("output.plots=false");  // the suite draws its own figures
      Job j;
      j.scene = &sc;
      j.solver = solver;
      j.lc = load_case(sc.case_file, sets);
      j.lc.scene.name = sc.name;
      jobs.push_back(std::move(j));
    }
  }
  if (stage)
    for (const auto& sc : suite.scenes) fs::create_directories(stage->dir() / sc.name);

  ValidationReport rep;
  rep.jobs.resize(jobs.size());
  rep.command_line = join(opt.info.argv, " ");
  const auto t_start = std::chrono::steady_clock::now();
  TaskPoolOptions po;
  po.term = opt.term;
  po.bar = opt.progress;
  po.header = fmt::format("{} ({} resolution)", suite.title, opt.full ? "full" : "default");
  po.unit = "jobs";
  run_task_pool(
      jobs.size(), opt.jobs, [&](std::size_t i) { return jobs[i].scene->name + "/" + jobs[i].solver; },
      [&](std::size_t i) {
        run_job(jobs[i], stage, opt.info, rep.jobs[i]);
        const JobResult& r = rep.jobs[i];
        if (r.status == "ok")
          return fmt::format("  {:<28} {:<9} ok     {:7.1f} s  {} waves", jobs[i].scene->name, jobs[i].solver, r.wall_s,
                             r.result.waves.size());
        std::string msg = r.message;
        if (msg.size() > 160) msg = msg.substr(0, 157) + "...";
        return fmt::format("  {:<28} {:<9} {:<6} {:7.1f} s  {}", jobs[i].scene->name, jobs[i].solver, r.status, r.wall_s,
                           msg);
      },
      po);

  rep.rows = build_rows(suite, rep.jobs, opt.full);
  for (const auto& r : rep.rows)
    if (r.pass) {
      ++rep.bands_checked;
      rep.bands_failed += !*r.pass;
    }
  if (!stage) {
    rep.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
    return rep;
  }
  write_errors_csv(stage->file("errors.csv"), rep.rows);
  write_suite_json(stage->file("suite.json"), suite, jobs, rep.jobs, opt.full);
  if (opt.plots) {
    std::string note;
    run_plot_script("../validation/plot_validation.py", {stage->dir().string()}, note);  // recorded in figure_log()
  }
  rep.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  write_report_md(stage->file("report.md"), suite, rep, opt.full);
  write_report_tex(stage->file("report.tex"), rep.rows);
  return rep;
}

}  // namespace smawave::io
