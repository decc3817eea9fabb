// The error table of the validation suite (errors.csv): built from the jobs' measurements
// (analysis::measure) and their matching per scene (analysis::compare); it reads, never measures.
#include <cmath>
#include <map>
#include <optional>

#include <fmt/format.h>

#include "smawave/core/units.hpp"
#include "internal.hpp"

namespace smawave::workflows {

namespace {

using analysis::Comparison;
using detail::join;
using detail::kSuiteSolvers;

double rel(double v, double ref) { return ref != 0.0 ? (v - ref) / std::abs(ref) : 0.0; }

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

const PaperValue* paper_of(const SuiteScene& sc, const std::string& quantity) {
  for (const auto& p : sc.paper)
    if (p.quantity == quantity) return &p;
  return nullptr;
}

struct SceneJobs {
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

// One scene's rows: its jobs, their comparison and what the rows share.
struct SceneTable {
  const SuiteScene& sc;
  const SuiteTolerances& tol;
  bool full;
  const SceneJobs& sj;
  const Comparison& c;
  const JobResult& kj;  // the key job
  std::vector<std::string> quantities;  // per key: "speed <kind>[ #n]"

  const Wave& key(std::size_t k) const { return kj.measured.waves[c.keys[k]]; }
  int index(const std::string& s, std::size_t k) const {
    auto it = c.match.find(s);
    return it == c.match.end() ? -1 : it->second[k];
  }
  const Wave* wave_of(const std::string& s, std::size_t k) const {
    const int i = index(s, k);
    return i < 0 ? nullptr : &sj.get(s)->measured.waves[static_cast<std::size_t>(i)];
  }
  const GaugeSpeed* xcorr_of(const std::string& s, std::size_t k) const {
    const int i = index(s, k);
    if (i < 0) return nullptr;
    const auto& xc = sj.get(s)->measured.xcorr;
    return static_cast<std::size_t>(i) < xc.size() ? &xc[static_cast<std::size_t>(i)] : nullptr;
  }
  std::optional<double> level_speed(const std::string& s, std::size_t k) const {
    auto it = c.level_speed.find(s);
    return it == c.level_speed.end() ? std::nullopt : it->second[k];
  }
  bool in_suite(const std::string& s) const { return sj.by_solver.count(s) > 0; }
  std::string status_note(const std::string& s) const {
    const JobResult* j = sj.get(s);
    if (!j) return std::string();
    if (j->status == "ok") return s + ": wave not found";
    return s + " " + j->status;
  }
  void finish_row(ErrorRow& r, const std::map<std::string, std::optional<double>>& v, double exact_tol,
                  const std::string& what) const;
};

// Fill the value columns and the band of one row from per-solver values.
void SceneTable::finish_row(ErrorRow& r, const std::map<std::string, std::optional<double>>& v, double exact_tol,
                            const std::string& what) const {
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
  for (const auto& s : kSuiteSolvers)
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
}

// The speed of key wave k: each solver's matched wave, or (no plateau-bounded front somewhere)
// the speed of the key wave's mid level that analysis::compare measured.
ErrorRow speed_row(const SceneTable& t, std::size_t k) {
  const Wave& kw = t.key(k);
  const bool level_all = t.c.level_all[k];
  ErrorRow r;
  r.scene = t.sc.name;
  r.quantity = t.quantities[k];
  r.unit = "m/s";
  std::map<std::string, std::optional<double>> v;
  std::vector<std::string> by_level;
  const double mid = 0.5 * (kw.stress_ahead + kw.stress_behind);
  for (const auto& s : kSuiteSolvers) {
    const Wave* w = t.wave_of(s, k);
    if (w && (!level_all || s == t.c.key)) {
      v[s] = w->speed;
    } else if (t.sj.ok(s)) {
      if (auto ls = t.level_speed(s, k)) {
        v[s] = *ls;
        by_level.push_back(s);
      }
    }
  }
  if (t.c.key != "reference") r.note = "no reference: waves keyed on " + t.c.key;
  if (kw.speed_leading > 0 && kw.speed_trailing > 0 && std::abs(kw.speed_leading - kw.speed_trailing) > 1e-6 * kw.speed)
    r.note = fmt::format("reference fan {:.0f}..{:.0f} m/s (mean shown)", kw.speed_trailing, kw.speed_leading);
  r.note += (r.note.empty() ? "" : "; ") + fmt::format("{:.0f} -> {:.0f} MPa", units::Pa_to_MPa(kw.stress_ahead),
                                                        units::Pa_to_MPa(kw.stress_behind));
  if (!by_level.empty())
    r.note += fmt::format("; {}: no front bounded by plateaus, speed of the {:.0f} MPa level crossing",
                          join(by_level, ", "), units::Pa_to_MPa(mid));
  if (const PaperValue* p = paper_of(t.sc, r.quantity)) {
    r.paper = p->paper;
    r.bekker = p->bekker;
    if (!p->note.empty()) r.note += "; " + p->note;
  }
  for (const auto& s : kSuiteSolvers)  // a speed that cannot be right is marked (analysis::flag_unresolved)
    if (const Wave* w = t.wave_of(s, k); w && !w->resolved && (!level_all || s == t.c.key))
      r.note += fmt::format("; {} UNRESOLVED: {}", s, w->unresolved_reason);
  t.finish_row(r, v, t.tol.exact_speed, "speed");
  return r;
}

// Overtaking: key waves that die inside the rod (not at an end).
void overtaking_rows(const SceneTable& t, std::vector<ErrorRow>& rows) {
  const double L = t.c.length;
  for (std::size_t k = 0; k < t.c.keys.size(); ++k) {
    const Wave& kw = t.key(k);
    if (!kw.died_t || !kw.died_x || *kw.died_x < 0.01 * L || *kw.died_x > 0.99 * L) continue;
    ErrorRow r;
    r.scene = t.sc.name;
    r.quantity = "overtaking time " + t.quantities[k].substr(6);
    r.unit = "ms";
    std::map<std::string, std::optional<double>> v;
    for (const auto& s : kSuiteSolvers)
      if (const Wave* w = t.wave_of(s, k); w && w->died_t) v[s] = units::s_to_ms(*w->died_t);
    if (const PaperValue* p = paper_of(t.sc, r.quantity)) {
      r.paper = p->paper;
      r.bekker = p->bekker;
      r.note = p->note;
    }
    r.note += (r.note.empty() ? "" : "; ") + fmt::format("reference: overtaken at x = {:.3f} m", *kw.died_x);
    t.finish_row(r, v, t.tol.exact_speed, "time");
    rows.push_back(r);
  }
}

// Reflection at the fixed end.
void reflection_row(const SceneTable& t, std::vector<ErrorRow>& rows) {
  const Reflection& kr = t.kj.measured.reflection;
  if (!kr.present) return;
  ErrorRow r;
  r.scene = t.sc.name;
  r.quantity = "reflected increment";
  r.unit = "MPa";
  std::map<std::string, std::optional<double>> v;
  for (const auto& s : kSuiteSolvers)
    if (t.sj.ok(s) && t.sj.get(s)->measured.reflection.present)
      v[s] = units::Pa_to_MPa(t.sj.get(s)->measured.reflection.reflected_increment);
  r.note = fmt::format("incident {:.1f} MPa; eq. (72b) {:.1f} MPa, eq. (74) {:.1f} MPa ({})",
                       units::Pa_to_MPa(kr.incident), units::Pa_to_MPa(kr.eq72b), units::Pa_to_MPa(kr.eq74), t.c.key);
  if (const PaperValue* p = paper_of(t.sc, r.quantity)) {
    if (p->eq == "72b") r.paper = units::Pa_to_MPa(kr.eq72b);
    else if (p->eq == "74") r.paper = units::Pa_to_MPa(kr.eq74);
    else r.paper = p->paper;
    if (!p->eq.empty()) r.note += "; paper column: eq. (" + p->eq + ")";
    if (!p->note.empty()) r.note += "; " + p->note;
  }
  t.finish_row(r, v, t.tol.exact_reflection, "increment");
  rows.push_back(r);
}

// The two measuring methods for key wave k: cross-correlation of gauges against front tracking
// over the same window (Measurements::window_speed).
ErrorRow methods_row(const SceneTable& t, std::size_t k) {
  ErrorRow r;
  r.scene = t.sc.name;
  r.quantity = t.quantities[k] + " (xcorr vs fronts)";
  r.unit = "m/s";
  r.rel_to = "fronts";
  r.band = fmt::format("gauge cross-correlation within {} of front tracking, each solver", pct(t.tol.methods));
  BandCheck b;
  std::vector<std::string> notes;
  for (const auto& s : kSuiteSolvers) {
    const Wave* w = t.wave_of(s, k);
    const GaugeSpeed* g = t.xcorr_of(s, k);
    if (!w || !g) continue;
    if (!g->ok) {
      notes.push_back(s + ": " + g->why);
      continue;
    }
    const auto& ws = t.sj.get(s)->measured.window_speed;  // one per wave, with the xcorr
    const auto i = static_cast<std::size_t>(t.index(s, k));
    const double fronts = i < ws.size() ? ws[i] : w->speed;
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
    // A reference fan has no single speed: its table speed is the jump-weighted mean over its
    // characteristics, the cross-correlation follows its steepest part; the two are not two
    // measurements of one number, so no band (a fan of MPM or MOL is judged: there the front
    // tracker did find a front).
    const bool ref_fan = s == "reference" && w->speed_leading > 0 && w->speed_trailing > 0 &&
                         w->speed_leading > 1.05 * w->speed_trailing;
    if (ref_fan)
      notes.push_back(fmt::format("reference: a fan ({:.0f}..{:.0f} m/s), no band", w->speed_trailing, w->speed_leading));
    else
      b.take(s, e, t.tol.methods, "");
    notes.push_back(fmt::format("{}: gauges {:.3g} -> {:.3g} m", s, g->x_first, g->x_second));
  }
  if (r.mpm && r.mol) r.mpm_mol_rel = rel(*r.mpm, *r.mol);
  if (b.any) r.pass = b.ok;
  for (auto& w : b.why) notes.push_back(w);
  r.note = join(notes, "; ");
  return r;
}

ErrorRow no_solver_row(const SuiteScene& sc, const SceneJobs& sj) {
  ErrorRow r;
  r.scene = sc.name;
  r.quantity = "run";
  std::vector<std::string> msgs;
  for (const auto& [s, j] : sj.by_solver) msgs.push_back(s + ": " + j->status + " (" + j->message + ")");
  r.note = "no solver ran: " + join(msgs, "; ");
  r.band = "every solver runs";
  r.pass = false;
  return r;
}

void scene_rows(const SceneTable& t, std::vector<ErrorRow>& rows) {
  for (std::size_t k = 0; k < t.c.keys.size(); ++k) rows.push_back(speed_row(t, k));
  overtaking_rows(t, rows);
  reflection_row(t, rows);
  for (std::size_t k = 0; k < t.c.keys.size(); ++k) rows.push_back(methods_row(t, k));
}

// Wave speeds, one row per key wave; repeated kinds are numbered.
std::vector<std::string> quantities_of(const JobResult& kj, const Comparison& c) {
  std::map<std::string, int> seen;
  std::vector<std::string> q(c.keys.size());
  for (std::size_t k = 0; k < c.keys.size(); ++k) {
    const Wave& kw = kj.measured.waves[c.keys[k]];
    const int nth = ++seen[kw.kind];
    q[k] = "speed " + kw.kind + (nth > 1 ? fmt::format(" #{}", nth) : "");
  }
  return q;
}

// Cross-scene ratios, from the speed rows.
ErrorRow ratio_row(const SuiteRatio& ra, const std::vector<ErrorRow>& rows) {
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
  return r;
}

}  // namespace

std::vector<ErrorRow> build_rows(const Suite& suite, const std::vector<JobResult>& jobs,
                                 const std::vector<Comparison>& compared, bool full) {
  std::vector<ErrorRow> rows;
  for (std::size_t i = 0; i < suite.scenes.size(); ++i) {
    const SuiteScene& sc = suite.scenes[i];
    SceneJobs sj;
    for (const auto& j : jobs)
      if (j.scene == sc.name) sj.by_solver[j.solver] = &j;
    if (sj.by_solver.empty()) continue;
    const Comparison& c = compared.at(i);
    if (c.key.empty()) {
      rows.push_back(no_solver_row(sc, sj));
      continue;
    }
    const JobResult& kj = *sj.get(c.key);
    SceneTable t{sc, suite.tol, full, sj, c, kj, quantities_of(kj, c)};
    scene_rows(t, rows);
  }
  for (const auto& ra : suite.ratios) rows.push_back(ratio_row(ra, rows));
  return rows;
}

}  // namespace smawave::workflows
