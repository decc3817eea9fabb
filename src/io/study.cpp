// Work-precision and stability studies (issue [study]); the method is described in
// include/smawave/io/study.hpp and the findings in docs/performance.md.
//
//   smawave study work-precision cases/verify_elastic.toml --out out/wp [--jobs N] [--full]
//   smawave study stability cases/stiff_mol.toml --out out/stab
#include "smawave/io/study.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <mutex>
#include <set>
#include <thread>
#include <unistd.h>

#include <fmt/format.h>

#include "smawave/core/clock.hpp"
#include "smawave/core/error.hpp"
#include "smawave/core/task_pool.hpp"
#include "smawave/core/text.hpp"
#include "smawave/material/model.hpp"
#include "smawave/point/integrator.hpp"
#include "smawave/rod/mol.hpp"
#include "smawave/rod/run.hpp"

namespace smawave::io {
namespace fs = std::filesystem;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();


template <class T>
std::vector<T> pick(const std::optional<std::vector<T>>& given, std::vector<T> short_default,
                    std::vector<T> full_default, bool full) {
  if (given) return *given;
  return full ? std::move(full_default) : std::move(short_default);
}

// ---------------------------------------------------------------------------------------------
// The runs of a study on the project's task pool (core/task_pool.hpp), with progress on stdout.

struct Task {
  std::string label;
  std::function<std::string()> run;  // returns a short status ("ok", "failed: ..."); never throws
};

void run_tasks(std::vector<Task>& tasks, int jobs, bool progress) {
  TaskPoolOptions po;
  po.term = progress ? stdout : nullptr;
  po.header = "study";
  run_task_pool(
      tasks.size(), jobs, [&](std::size_t i) { return tasks[i].label; },
      [&](std::size_t i) {
        const auto w0 = std::chrono::steady_clock::now();
        std::string status = tasks[i].run();
        if (status.size() > 90) status = status.substr(0, 87) + "...";
        const double w = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
        return fmt::format("{}: {} ({:.2f} s)", tasks[i].label, status, w);
      },
      po);
}

// The message of any failure of a run, with the solver's own diagnosis.
std::string failure_message(const std::exception_ptr& ep) {
  try {
    std::rethrow_exception(ep);
  } catch (const SolverError& e) {
    return fmt::format("{} [{} {}]", e.what(), e.flag_name(), e.flag());
  } catch (const InputError& e) {
    return std::string("input: ") + e.what();
  } catch (const std::exception& e) {
    return e.what();
  } catch (...) {
    return "unknown exception";
  }
}

std::string short_status(bool failed, const std::string& message) {
  return failed ? "failed: " + message : "ok";
}

std::string num(double v) {
  if (!std::isfinite(v)) return "";
  return fmt::format("{:.6g}", v + 0.0);  // + 0.0: no -0 in a table
}

std::string csv_text(const std::string& s) { return csv_field(s); }

// Traits from the point integrator registry (point/integrator.hpp).
const PointTraits& traits(const std::string& method) {
  return point_integrator_entry(id_of(point_integrators(), method, "solver.point_integrator")).traits;
}
bool is_fixed_step(const std::string& method) { return traits(method).fixed_step; }
bool is_arkode(const std::string& method) { return traits(method).package == SundialsPackage::arkode; }

// ---------------------------------------------------------------------------------------------
// Point level: a strain path driven by advance() calls of a macro step.

struct PointProblem {
  std::string name;
  MaterialParams material;
  Physics physics;
  double eps_dot = 0.0;  // signed, 1/s
  double t_end = 0.0;    // s
};

PointProblem point_problem(const Scene& s, double strain_max_override) {
  if (s.point.control != "strain")
    throw InputError(s.source, "point.control", s.point.control, "the study drives strain-controlled paths only");
  PointProblem p;
  p.name = s.name;
  p.material = s.material;
  p.physics = s.physics;
  const double peak = strain_max_override > 0.0 ? std::copysign(strain_max_override, s.point.strain_max)
                                                 : s.point.strain_max;
  if (peak == 0.0 || s.point.strain_rate == 0.0)
    throw InputError(s.source, "point.strain_max", num(peak), "the study needs a nonzero peak strain and rate");
  p.eps_dot = std::copysign(std::abs(s.point.strain_rate), peak);
  p.t_end = std::abs(peak / s.point.strain_rate);
  return p;
}

PointIntegratorOptions point_options(const PointIntegratorOptions& base, double rtol) {
  PointIntegratorOptions o = base;
  const PointIntegratorOptions defaults;
  o.rtol = rtol;
  for (std::size_t i = 0; i < o.atol.size(); ++i) o.atol[i] = defaults.atol[i] * rtol / defaults.rtol;
  return o;
}

struct PathOut {
  bool failed = false;
  std::string message;
  double dt = 0.0;
  std::vector<double> stress;  // at the end of each macro step
  PointStats stats;
  double cpu_best = 0.0;  // s, whole path
};

PathOut drive_path(const PointProblem& p, const std::string& method, const PointIntegratorOptions& o, double dt,
                   int repeats, long step_budget) {
  PathOut out;
  out.dt = dt;
  const long n = static_cast<long>(std::floor(p.t_end / dt + 1e-9));
  double t = 0.0;
  try {
    if (n < 1) throw InputError("", "study.dt", num(dt), "the step is longer than the path");
    const Model1D model(p.material, p.physics);
    auto integ = make_point_integrator(method, model, o);
    out.cpu_best = std::numeric_limits<double>::infinity();
    for (int r = 0; r < std::max(1, repeats); ++r) {
      integ->reset_stats();
      out.stress.assign(static_cast<std::size_t>(n), 0.0);
      State1D y;
      PointHint hint;
      const double c0 = thread_cpu_seconds();
      for (long i = 0; i < n; ++i) {
        t = static_cast<double>(i) * dt;
        integ->advance(y, p.eps_dot, dt, &hint);
        if (!std::isfinite(y.stress) || !std::isfinite(y.eps_tr) || !std::isfinite(y.eps_p))
          throw SolverError(method, "advance", 0, "NON_FINITE", t + dt,
                            "first non-finite state value at strain " + num(p.eps_dot * (t + dt)));
        if (step_budget > 0 && integ->stats().steps > step_budget)
          throw SolverError(method, "study", 0, "STUDY_STEP_BUDGET", t + dt,
                            fmt::format("more than {} internal steps along the path (stiffness-limited)", step_budget));
        out.stress[static_cast<std::size_t>(i)] = y.stress;
      }
      out.cpu_best = std::min(out.cpu_best, thread_cpu_seconds() - c0);
    }
    out.stats = integ->stats();
  } catch (...) {
    out.failed = true;
    out.message = failure_message(std::current_exception());
    out.stress.clear();
  }
  return out;
}

// max_i |sigma_i - sigma_ref(t_i)| / max |sigma_ref|, the reference linearly interpolated
// (exact when dt is a multiple of the reference's step).
double path_error(const PathOut& run, const PathOut& ref) {
  if (run.failed || ref.failed || ref.stress.empty()) return kNaN;
  double peak = 0.0;
  for (double v : ref.stress) peak = std::max(peak, std::abs(v));
  if (peak <= 0.0) return kNaN;
  const double tmax = ref.dt * static_cast<double>(ref.stress.size());
  double err = 0.0;
  for (std::size_t i = 0; i < run.stress.size(); ++i) {
    const double t = run.dt * static_cast<double>(i + 1);
    if (t > tmax * (1.0 + 1e-9)) break;
    const double u = t / ref.dt - 1.0;  // index in ref.stress
    double sref;
    if (u <= 0.0) {
      sref = ref.stress[0] * (t / ref.dt);
    } else {
      const std::size_t j = std::min(static_cast<std::size_t>(std::floor(u + 1e-9)), ref.stress.size() - 1);
      const double w = std::clamp(u - static_cast<double>(j), 0.0, 1.0);
      sref = j + 1 < ref.stress.size() && w > 1e-9 ? (1.0 - w) * ref.stress[j] + w * ref.stress[j + 1] : ref.stress[j];
    }
    err = std::max(err, std::abs(run.stress[i] - sref));
  }
  return err / peak;
}

// A tightly converged path: the first of a chain of tight settings that succeeds (ARKODE's DIRK
// first: at rtol 1e-12 CVODE's BDF stays ~5e-9 away from the two ARKODE methods, which agree to
// ~1e-11), checked against the explicit ERK where that succeeds too.
PathOut converged_path(const PointProblem& p, double dt_ref, double rtol, std::string& what) {
  const std::vector<std::pair<std::string, double>> chain = {
      {"arkode-dirk", rtol}, {"cvode-bdf", rtol}, {"arkode-dirk", rtol * 100.0}, {"cvode-bdf", rtol * 100.0}};
  PathOut out;
  std::string failures;
  for (const auto& [m, tol] : chain) {
    out = drive_path(p, m, point_options({}, tol), dt_ref, 1, 0);
    if (!out.failed) {
      what = fmt::format("{} rtol={:g} dt={:g}us", m, tol, dt_ref * 1e6);
      const PathOut check = drive_path(p, "arkode-erk", point_options({}, tol), dt_ref, 1, 20000000);
      if (!check.failed) what += fmt::format(" (arkode-erk agrees to {:.1e})", path_error(check, out));
      return out;
    }
    failures += (failures.empty() ? "" : "; ") + m + ": " + out.message;
  }
  what = "no converged reference (" + failures + ")";
  return out;
}

double failures_of(const PointStats& s) {
  return static_cast<double>(s.error_test_fails + s.conv_fails + s.not_converged);
}

// ---------------------------------------------------------------------------------------------
// Rod level.

struct RodOut {
  bool failed = false;
  std::string message;
  RodResult r;  // gauges and profiles only
  double cpu = 0.0;
};

RodOut run_rod_safely(const Scene& s) {
  RodOut o;
  const double c0 = thread_cpu_seconds();
  try {
    o.r = run_rod(s);
    o.r.xt = {};
    for (const auto& g : o.r.gauges)
      for (std::size_t i = 0; i < g.stress.size(); ++i)
        if (!std::isfinite(g.stress[i]))
          throw SolverError(name_of(s.solver.rod), "output", 0, "NON_FINITE", g.t[i],
                            fmt::format("first non-finite gauge stress at x = {:g} m", g.x));
    for (const auto& pr : o.r.profiles)
      for (std::size_t i = 0; i < pr.stress.size(); ++i)
        if (!std::isfinite(pr.stress[i]))
          throw SolverError(name_of(s.solver.rod), "output", 0, "NON_FINITE", pr.t,
                            fmt::format("first non-finite profile stress at x = {:g} m", pr.x[i]));
  } catch (...) {
    o.failed = true;
    o.message = failure_message(std::current_exception());
    o.r = {};
  }
  o.cpu = thread_cpu_seconds() - c0;
  return o;
}

double stat(const RodResult& r, const std::string& key) {
  auto it = r.stats.find(key);
  return it == r.stats.end() || !std::isfinite(it->second) ? 0.0 : it->second;
}

double rod_rhs(const RodResult& r) {
  if (r.solver == "mpm") return stat(r, "point_rhs_evals");
  return stat(r, "rhs_explicit") + stat(r, "rhs_implicit");
}
double rod_updates(const RodResult& r) {
  return r.solver == "mpm" ? stat(r, "particle_updates") : stat(r, "cell_updates");
}

// First time the series reaches `level` (sign-aware), linearly interpolated; NaN if never.
double first_crossing(const std::vector<double>& t, const std::vector<double>& s, double level) {
  const double sg = level < 0.0 ? -1.0 : 1.0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (sg * s[i] >= sg * level) {
      if (i == 0) return t[0];
      const double a = sg * s[i - 1], b = sg * s[i], L = sg * level;
      const double w = b > a ? (L - a) / (b - a) : 1.0;
      return t[i - 1] + w * (t[i] - t[i - 1]);
    }
  }
  return kNaN;
}

// Half of the first plateau of a gauge signal: after |s| first exceeds 5 % of its peak, the first
// window (2 % of the record) over which it varies by less than 2 % of the peak.
double half_plateau(const std::vector<double>& s) {
  double peak = 0.0;
  for (double v : s) peak = std::max(peak, std::abs(v));
  if (peak <= 0.0) return 0.0;
  std::size_t i0 = 0;
  while (i0 < s.size() && std::abs(s[i0]) <= 0.05 * peak) ++i0;
  if (i0 == s.size()) return 0.0;
  const std::size_t w = std::max<std::size_t>(3, s.size() / 50);
  for (std::size_t i = i0; i + w < s.size(); ++i) {
    double lo = s[i], hi = s[i];
    for (std::size_t k = i; k <= i + w; ++k) {
      lo = std::min(lo, s[k]);
      hi = std::max(hi, s[k]);
    }
    if (hi - lo < 0.02 * peak) return 0.5 * s[i];
  }
  return 0.5 * std::copysign(peak, s[i0]);
}

struct RodErr {
  double arrival = kNaN, profile = kNaN;
  double total() const {
    if (std::isnan(arrival)) return profile;
    if (std::isnan(profile)) return arrival;
    return std::max(arrival, profile);
  }
};

RodErr rod_error(const RodResult& run, const RodResult& ref, const Scene& s) {
  RodErr e;
  const double T = s.output.end_time;
  // Arrival times.
  for (const auto& gr : ref.gauges) {
    const GaugeSeries* g = nullptr;
    for (const auto& c : run.gauges)
      if (std::abs(c.x - gr.x) < 1e-9 * std::max(1.0, s.rod.length)) g = &c;
    if (!g || gr.t.empty()) continue;
    const double level = half_plateau(gr.stress);
    if (level == 0.0) continue;
    const double tref = first_crossing(gr.t, gr.stress, level);
    if (std::isnan(tref)) continue;
    const double t = first_crossing(g->t, g->stress, level);
    const double err = std::isnan(t) ? 1.0 : std::abs(t - tref) / std::max(tref, 0.02 * T);
    e.arrival = std::isnan(e.arrival) ? err : std::max(e.arrival, err);
  }
  // Final profile, L1 over the reference's points.
  if (!ref.profiles.empty() && !run.profiles.empty()) {
    const Profile& pr = ref.profiles.back();
    const Profile& pu = run.profiles.back();
    std::vector<std::pair<double, double>> a, b;
    for (std::size_t i = 0; i < pr.x.size(); ++i) a.emplace_back(pr.x[i], pr.stress[i]);
    for (std::size_t i = 0; i < pu.x.size(); ++i) b.emplace_back(pu.x[i], pu.stress[i]);
    std::sort(a.begin(), a.end());
    std::sort(b.begin(), b.end());
    double peak = 0.0;
    for (const auto& [x, v] : a) peak = std::max(peak, std::abs(v));
    if (a.size() >= 2 && b.size() >= 2 && peak > 0.0) {
      auto at = [&](double x) {
        if (x <= b.front().first) return b.front().second;
        if (x >= b.back().first) return b.back().second;
        auto it = std::lower_bound(b.begin(), b.end(), std::make_pair(x, -std::numeric_limits<double>::infinity()));
        const auto& [x1, v1] = *it;
        const auto& [x0, v0] = *(it - 1);
        return x1 > x0 ? v0 + (v1 - v0) * (x - x0) / (x1 - x0) : v1;
      };
      double integral = 0.0;
      for (std::size_t i = 1; i < a.size(); ++i) {
        const double d0 = std::abs(at(a[i - 1].first) - a[i - 1].second);
        const double d1 = std::abs(at(a[i].first) - a[i].second);
        integral += 0.5 * (d0 + d1) * (a[i].first - a[i - 1].first);
      }
      e.profile = integral / (s.rod.length * peak);
    }
  }
  return e;
}

// The scene a study run uses: the case with a final profile and gauges, no plots.
Scene study_scene(const Scene& base) {
  Scene s = base;
  s.output.plots = false;
  s.output.profile_times = {s.output.end_time};
  s.output.profile_points = 0;
  if (s.output.gauges.empty()) s.output.gauges = {0.75 * s.rod.length, 0.5 * s.rod.length, 0.25 * s.rod.length};
  return s;
}

Scene with_mol(Scene s, const std::string& integ, int cells, double rtol) {
  const double ratio = s.solver.rtol > 0.0 ? s.solver.atol / s.solver.rtol : 1e-3;
  s.solver.rod = RodSolver::mol;
  s.solver.mol_integrator = id_of(mol_integrators(), integ, "solver.mol_integrator");
  s.rod.cells = cells;
  s.solver.rtol = rtol;
  s.solver.atol = rtol * ratio;
  return s;
}

Scene with_mpm(Scene s, const std::string& point_integ, int cells) {
  s.solver.rod = RodSolver::mpm;
  // The MPM rod caps its step at the x-t snapshot interval (auto: end_time / 300); the study wants
  // the step the CFL factor gives, so the snapshots (unused here) are made sparse.
  s.output.xt_interval = std::max(s.output.xt_interval, s.output.end_time / 15.0);
  s.solver.point_integrator = id_of(point_integrators(), point_integ, "solver.point_integrator");
  s.rod.cells = cells;
  return s;
}

bool has_rod(const Scene& s) { return !s.loading.history.empty(); }

struct Levels {
  bool point = true, rod = true;
};

// Which levels a study runs (--level), checked; a case without a [loading] history has no rod level.
Levels levels(const LoadedCase& lc, const StudyOptions& opt, std::vector<std::string>& notes) {
  if (opt.level != "all" && opt.level != "point" && opt.level != "rod")
    throw InputError("", "--level", opt.level, "expected point, rod or all");
  if (opt.level != "point" && !has_rod(lc.scene))
    notes.push_back("study: " + lc.scene.source + " has no [loading] history: the rod level is skipped");
  if (lc.scene.output.fields != FieldFormat::none)  // a study runs hundreds of variants: no fields for each
    notes.push_back("study: output.fields = \"" + config::name_of(lc.scene.output.fields) +
                    "\" is for `smawave run`; a study writes no full fields");
  return {opt.level != "rod", opt.level != "point" && has_rod(lc.scene)};
}

std::string tol_label(double tol) { return fmt::format("rtol={:g}", tol); }

std::vector<std::string> or_all(const std::vector<std::string>& given, const std::vector<std::string>& all) {
  return given.empty() ? all : given;
}

void plot(const OutputStage& stage, const std::string& kind, const StudyOptions& opt, std::vector<std::string>& /*notes*/) {
  if (!opt.plots) return;
  std::string note;
  run_plot_script("plot_study.py", {stage.dir().string(), kind}, note);  // recorded in figure_log()
}

}  // namespace

// ---------------------------------------------------------------------------------------------

void write_work_precision_csv(const fs::path& file, const std::vector<WorkPrecisionRow>& rows) {
  auto out = open_out(file);
  out << "level,problem,solver,method,sweep,setting,tolerance,dt_s,cells,outcome,error,error_arrival,"
         "error_profile,cpu_s,cpu_per_update_s,updates,rhs_evals,steps,failures,reference,message\n";
  for (const auto& r : rows)
    out << fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", r.level, csv_text(r.problem),
                       r.solver, r.method, r.sweep, csv_text(r.setting), num(r.tolerance), num(r.dt),
                       r.cells > 0 ? std::to_string(r.cells) : "", r.failed ? "failed" : "ok",
                       r.failed ? "" : num(r.error), r.failed ? "" : num(r.error_arrival),
                       r.failed ? "" : num(r.error_profile), num(r.cpu_s), num(r.cpu_per_update), num(r.updates),
                       num(r.rhs_evals), num(r.steps), num(r.failures), csv_text(r.reference), csv_text(r.message));
}

void write_stability_csv(const fs::path& file, const std::vector<StabilityRow>& rows) {
  auto out = open_out(file);
  out << "level,solver,method,parameter,value,outcome,error,cpu_s,rhs_evals,steps,message\n";
  for (const auto& r : rows)
    out << fmt::format("{},{},{},{},{},{},{},{},{},{},{}\n", r.level, r.solver, r.method, r.parameter, num(r.value),
                       r.outcome, r.error >= 0.0 ? num(r.error) : "", num(r.cpu_s), num(r.rhs_evals), num(r.steps),
                       csv_text(r.message));
}

// ---------------------------------------------------------------------------------------------

std::vector<WorkPrecisionRow> study_work_precision(const LoadedCase& lc, const StudyOptions& opt,
                                                   const OutputStage& stage, std::vector<std::string>& notes) {
  const Levels lv = levels(lc, opt, notes);
  const bool full = opt.full, do_point = lv.point, do_rod = lv.rod;

  const auto pmethods = or_all(opt.point_methods, point_integrator_names());
  const auto mmethods = or_all(opt.mol_methods, mol_integrator_names());
  const auto tols = pick(opt.tolerances, {1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10},
                         {1e-2, 3e-3, 1e-3, 3e-4, 1e-4, 3e-5, 1e-5, 3e-6, 1e-6, 3e-7, 1e-7, 3e-8, 1e-8, 3e-9,
                          1e-9, 3e-10, 1e-10},
                         full);
  const auto steps = pick(opt.macro_steps, {1e-6, 5e-7, 2e-7, 1e-7, 5e-8, 2e-8, 1e-8},
                          {1e-6, 5e-7, 2e-7, 1e-7, 5e-8, 2e-8, 1e-8, 5e-9, 2e-9, 1e-9}, full);
  const int repeats = opt.repeats > 0 ? opt.repeats : (full ? 5 : 3);

  // Point problems, loaded here (not in the threads).
  std::vector<PointProblem> problems;
  if (do_point) {
    std::vector<std::string> files = opt.point_cases;
    if (files.empty())
      files = {(source_dir() / "cases" / "fig08_backbone.toml").string(),
               (source_dir() / "cases" / "fig16_rate_3000.toml").string()};
    for (const auto& f : files) problems.push_back(point_problem(load_case(f).scene, opt.point_strain_max));
  }
  double dt_ref = opt.macro_step;
  for (double dt : steps) dt_ref = std::min(dt_ref, dt);

  std::vector<Task> tasks;
  // Point references first (the longest runs start first).
  std::vector<PathOut> point_ref(problems.size());
  std::vector<std::string> point_ref_what(problems.size());
  for (std::size_t ip = 0; ip < problems.size(); ++ip)
    tasks.push_back({"point " + problems[ip].name + " reference", [&, ip] {
                       point_ref[ip] = converged_path(problems[ip], dt_ref, 1e-12, point_ref_what[ip]);
                       return short_status(point_ref[ip].failed, point_ref_what[ip]);
                     }});

  // Rod reference.
  const Scene base = study_scene(lc.scene);
  const std::vector<int> cells = pick(opt.rod_cells, {50, 100, 200}, {50, 100, 200, 400, 800}, full);
  const auto rtols = pick(opt.rod_tolerances, {1e-3, 1e-5, 1e-7}, {1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8}, full);
  const int base_cells = opt.base_cells > 0 ? opt.base_cells : (full ? 200 : 100);
  const double base_rtol = opt.base_rtol > 0.0 ? opt.base_rtol : (full ? 1e-6 : 1e-5);
  int finest = base_cells;
  for (int c : cells) finest = std::max(finest, c);
  const int ref_cells = opt.reference_cells > 0 ? opt.reference_cells : 2 * finest;
  RodOut rod_ref;
  std::string rod_ref_what;
  if (do_rod) {
    tasks.push_back({"rod " + base.name + " reference", [&] {
                       if (base.physics.elastic()) {
                         Scene s = base;
                         s.solver.rod = RodSolver::reference;
                         s.solver.backbone = Backbone::rate_independent;  // elastic: the backbone is a line
                         rod_ref = run_rod_safely(s);
                         rod_ref_what = "exact reference (run_reference)";
                       } else {
                         rod_ref = run_rod_safely(with_mol(base, "imex", ref_cells, 1e-8));
                         rod_ref_what = fmt::format("converged MOL (imex, {} cells, rtol 1e-8)", ref_cells);
                       }
                       return short_status(rod_ref.failed, rod_ref.message);
                     }});
  }

  // Point runs.
  struct PointJob {
    std::size_t problem;
    std::string method, sweep, setting;
    double tol, dt;
    PathOut out;
  };
  std::vector<PointJob> pjobs;
  for (std::size_t ip = 0; ip < problems.size(); ++ip)
    for (const auto& m : pmethods) {
      if (is_fixed_step(m)) {
        for (double dt : steps)
          pjobs.push_back({ip, m, "step", fmt::format("dt={:g}us", dt * 1e6), PointIntegratorOptions{}.rtol, dt, {}});
      } else {
        for (double tol : tols) pjobs.push_back({ip, m, "tolerance", tol_label(tol), tol, opt.macro_step, {}});
      }
    }
  // Rod runs (deduplicated: the base point is shared by the two MOL sweeps).
  struct RodJob {
    std::string solver, method;
    int cells;
    double rtol;
    RodOut out;
  };
  std::vector<RodJob> rjobs;
  struct RodRowSpec {
    std::size_t job;
    std::string sweep;
  };
  std::vector<RodRowSpec> rrows;
  auto add_rod = [&](const std::string& solver, const std::string& method, int c, double rtol, const std::string& sweep) {
    std::size_t k = 0;
    while (k < rjobs.size() && !(rjobs[k].solver == solver && rjobs[k].method == method && rjobs[k].cells == c &&
                                 rjobs[k].rtol == rtol))
      ++k;
    if (k == rjobs.size()) rjobs.push_back({solver, method, c, rtol, {}});
    rrows.push_back({k, sweep});
  };
  if (do_rod) {
    for (const auto& m : mmethods) {
      for (double tol : rtols) add_rod("mol", m, base_cells, tol, "tolerance");
      for (int c : cells) add_rod("mol", m, c, base_rtol, "resolution");
    }
    for (const auto& m : pmethods)
      for (int c : cells) add_rod("mpm", m, c, 0.0, "resolution");
  }

  for (auto& j : pjobs)
    tasks.push_back({fmt::format("point {} {} {}", problems[j.problem].name, j.method, j.setting), [&, pj = &j] {
                       const auto o = point_options({}, pj->tol);
                       pj->out = drive_path(problems[pj->problem], pj->method, o, pj->dt, repeats, 0);
                       return short_status(pj->out.failed, pj->out.message);
                     }});
  for (auto& j : rjobs)
    tasks.push_back({j.solver == "mol" ? fmt::format("rod mol {} cells={} {}", j.method, j.cells, tol_label(j.rtol))
                                       : fmt::format("rod mpm {} cells={}", j.method, j.cells),
                     [&, rj = &j] {
                       rj->out = run_rod_safely(rj->solver == "mol" ? with_mol(base, rj->method, rj->cells, rj->rtol)
                                                                    : with_mpm(base, rj->method, rj->cells));
                       return short_status(rj->out.failed, rj->out.message);
                     }});
  run_tasks(tasks, opt.jobs, opt.progress);

  // Rows.
  std::vector<WorkPrecisionRow> rows;
  for (const auto& j : pjobs) {
    WorkPrecisionRow r;
    r.level = "point";
    r.problem = problems[j.problem].name;
    r.solver = "point";
    r.method = j.method;
    r.sweep = j.sweep;
    r.setting = j.setting;
    r.tolerance = j.sweep == "tolerance" ? j.tol : kNaN;
    r.dt = j.dt;
    r.failed = j.out.failed;
    r.message = j.out.message;
    r.reference = point_ref_what[j.problem];
    if (!r.failed) {
      r.error = path_error(j.out, point_ref[j.problem]);
      r.cpu_s = j.out.cpu_best;
      r.updates = static_cast<double>(j.out.stats.calls);
      r.cpu_per_update = r.updates > 0 ? r.cpu_s / r.updates : kNaN;
      r.rhs_evals = static_cast<double>(j.out.stats.rhs_evals);
      r.steps = static_cast<double>(j.out.stats.steps);
      r.failures = failures_of(j.out.stats);
      if (std::isnan(r.error)) r.message = "no reference: " + point_ref_what[j.problem];
    }
    rows.push_back(r);
  }
  for (const auto& spec : rrows) {
    const RodJob& j = rjobs[spec.job];
    WorkPrecisionRow r;
    r.level = "rod";
    r.problem = base.name;
    r.solver = j.solver;
    r.method = j.method;
    r.sweep = spec.sweep;
    r.cells = j.cells;
    r.setting = spec.sweep == "tolerance" ? tol_label(j.rtol) : fmt::format("cells={}", j.cells);
    r.tolerance = j.solver == "mol" ? j.rtol : kNaN;
    r.failed = j.out.failed;
    r.message = j.out.message;
    r.reference = rod_ref.failed ? "none: " + rod_ref.message : rod_ref_what;
    r.cpu_s = j.out.cpu;
    if (!r.failed) {
      const auto& res = j.out.r;
      r.dt = j.solver == "mpm" ? stat(res, "dt_s") : kNaN;
      if (!rod_ref.failed) {
        const RodErr e = rod_error(res, rod_ref.r, base);
        r.error_arrival = e.arrival;
        r.error_profile = e.profile;
        r.error = e.total();
      } else {
        r.error = r.error_arrival = r.error_profile = kNaN;
      }
      r.updates = rod_updates(res);
      r.cpu_per_update = r.updates > 0 ? r.cpu_s / r.updates : kNaN;
      r.rhs_evals = rod_rhs(res);
      r.steps = stat(res, "steps");
      r.failures = stat(res, "err_test_fails") + stat(res, "nonlin_conv_fails") + stat(res, "point_error_test_fails") +
                   stat(res, "point_conv_fails") + stat(res, "point_not_converged");
    }
    rows.push_back(r);
  }
  if (do_rod && rod_ref.failed) notes.push_back("study: the rod reference failed: " + rod_ref.message);
  for (std::size_t ip = 0; ip < problems.size(); ++ip)
    if (point_ref[ip].failed) notes.push_back("study: the point reference failed: " + point_ref_what[ip]);

  write_work_precision_csv(stage.file("work_precision.csv"), rows);
  plot(stage, "work-precision", opt, notes);
  return rows;
}

// ---------------------------------------------------------------------------------------------

std::vector<StabilityRow> study_stability(const LoadedCase& lc, const StudyOptions& opt, const OutputStage& stage,
                                          std::vector<std::string>& notes) {
  const Levels lv = levels(lc, opt, notes);
  const bool full = opt.full, do_point = lv.point, do_rod = lv.rod;
  const bool elastic = lc.scene.physics.elastic();
  if (elastic) notes.push_back("study: the scene is elastic: the stiffness sweeps (z_scale, n) are skipped");

  const auto pmethods = or_all(opt.point_methods, point_integrator_names());
  const auto mmethods = or_all(opt.mol_methods, mol_integrator_names());
  const auto dts = pick(opt.stab_steps, {1e-8, 1e-7, 1e-6, 1e-5}, {1e-9, 3e-9, 1e-8, 3e-8, 1e-7, 3e-7, 1e-6, 3e-6, 1e-5}, full);
  const auto cfls = pick(opt.stab_cfl, {0.25, 0.5, 0.9, 1.0, 1.05, 1.2, 1.5, 2.0},
                         {0.1, 0.25, 0.5, 0.75, 0.9, 0.95, 1.0, 1.02, 1.05, 1.1, 1.2, 1.5, 2.0, 3.0}, full);
  const auto zs = elastic ? std::vector<double>{} : pick(opt.stab_z_scales, {1.0, 0.1, 0.01, 0.001},
                                                         {1.0, 0.3, 0.1, 0.03, 0.01, 0.003, 0.001}, full);
  const auto ns = elastic ? std::vector<double>{} : pick(opt.stab_n, {3.0, 5.0, 10.0, 20.0},
                                                         {2.0, 3.0, 4.0, 5.0, 7.0, 10.0, 15.0, 20.0, 30.0}, full);
  const auto stols = pick(opt.stab_tolerances, {1e-2, 1e-4, 1e-6, 1e-8}, {1e-1, 1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10}, full);
  const int cells = opt.stab_cells > 0 ? opt.stab_cells : std::min(lc.scene.rod.cells, full ? 200 : 100);
  const double macro = opt.macro_step;
  const Scene base = study_scene(lc.scene);

  // Physics variants: 0 = the case; then one per z_scale and n (the case's own value re-uses 0).
  struct Variant {
    std::string parameter;
    double value;
    MaterialParams mat;
  };
  std::vector<Variant> variants{{"case", 1.0, base.material}};
  auto variant_of = [&](const std::string& par, double v) -> std::size_t {
    MaterialParams m = base.material;
    if (par == "z_scale") {
      m.Z1 *= v;
      m.Z2 *= v;
    } else {
      m.n1 = m.n2 = v;
    }
    if (m.Z1 == base.material.Z1 && m.Z2 == base.material.Z2 && m.n1 == base.material.n1 && m.n2 == base.material.n2)
      return 0;
    variants.push_back({par, v, m});
    return variants.size() - 1;
  };
  struct Sweep {
    std::string parameter;
    double value;
    std::size_t variant;
  };
  std::vector<Sweep> physics_sweeps;
  for (double z : zs) physics_sweeps.push_back({"z_scale", z, variant_of("z_scale", z)});
  for (double n : ns) physics_sweeps.push_back({"n", n, variant_of("n", n)});

  std::vector<Task> tasks;

  // Point level.
  PointProblem pp;
  if (do_point) pp = point_problem(base, opt.point_strain_max);
  double dt_ref = macro;
  for (double dt : dts) dt_ref = std::min(dt_ref, dt);
  std::vector<PathOut> pref(do_point ? variants.size() : 0);
  std::vector<std::string> pref_what(pref.size());
  for (std::size_t v = 0; v < pref.size(); ++v)
    tasks.push_back({fmt::format("point reference {}={:g}", variants[v].parameter, variants[v].value), [&, v] {
                       PointProblem q = pp;
                       q.material = variants[v].mat;
                       pref[v] = converged_path(q, dt_ref, 1e-10, pref_what[v]);
                       return short_status(pref[v].failed, pref_what[v]);
                     }});
  struct PJob {
    std::string method, parameter;
    double value;
    std::size_t variant;
    PointIntegratorOptions o;
    double dt;
    PathOut out;
  };
  std::vector<PJob> pjobs;
  if (do_point)
    for (const auto& m : pmethods) {
      const PointIntegratorOptions defaults = point_options(base.solver.point, base.solver.point.rtol);
      for (double dt : dts) {
        PointIntegratorOptions o = defaults;
        if (is_arkode(m)) o.fixed_step = dt;  // one internal step per call: the method's own stability
        pjobs.push_back({m, "dt_us", dt * 1e6, 0, o, dt, {}});
      }
      for (const auto& sw : physics_sweeps) pjobs.push_back({m, sw.parameter, sw.value, sw.variant, defaults, macro, {}});
      for (double tol : stols) {
        PointIntegratorOptions o = defaults;
        if (is_fixed_step(m))
          o.iter_tol = tol;
        else
          o = point_options(base.solver.point, tol);
        pjobs.push_back({m, is_fixed_step(m) ? "iter_tol" : "rtol", tol, 0, o, macro, {}});
      }
    }
  for (auto& j : pjobs)
    tasks.push_back({fmt::format("point {} {}={:g}", j.method, j.parameter, j.value), [&, pj = &j] {
                       PointProblem q = pp;
                       q.material = variants[pj->variant].mat;
                       pj->out = drive_path(q, pj->method, pj->o, pj->dt, 1, opt.point_step_budget);
                       return short_status(pj->out.failed, pj->out.message);
                     }});

  // Rod level.
  struct RJob {
    std::string solver, method, parameter;
    double value;
    std::size_t variant;  // physics variant (MOL); MPM: 0
    Scene scene;
    RodOut out;
  };
  std::vector<RJob> rjobs;
  // References: per physics variant a tight MOL (bdf, then imex) at the same cells; MPM: cfl 0.1.
  std::vector<RodOut> mol_ref(do_rod && !mmethods.empty() ? variants.size() : 0);
  std::vector<std::string> mol_ref_what(mol_ref.size());
  RodOut mpm_ref;
  if (do_rod) {
    for (std::size_t v = 0; v < mol_ref.size(); ++v)
      tasks.push_back({fmt::format("rod mol reference {}={:g}", variants[v].parameter, variants[v].value), [&, v] {
                         std::string fails;
                         for (const char* m : {"bdf", "imex"}) {
                           Scene s = with_mol(base, m, cells, 1e-8);
                           s.material = variants[v].mat;
                           mol_ref[v] = run_rod_safely(s);
                           if (!mol_ref[v].failed) {
                             mol_ref_what[v] = fmt::format("mol {} rtol 1e-8, {} cells", m, cells);
                             return std::string("ok");
                           }
                           fails += std::string(fails.empty() ? "" : "; ") + m + ": " + mol_ref[v].message;
                         }
                         mol_ref_what[v] = "no converged reference (" + fails + ")";
                         return "failed: " + mol_ref_what[v];
                       }});
    tasks.push_back({"rod mpm reference cfl=0.1", [&] {
                       Scene s = with_mpm(base, name_of(base.solver.point_integrator), cells);
                       s.rod.cfl = 0.1;
                       mpm_ref = run_rod_safely(s);
                       return short_status(mpm_ref.failed, mpm_ref.message);
                     }});
    for (double c : cfls) {
      Scene s = with_mpm(base, name_of(base.solver.point_integrator), cells);
      s.rod.cfl = c;
      s.solver.force_dt = true;
      rjobs.push_back({"mpm", name_of(base.solver.point_integrator), "cfl", c, 0, s, {}});
    }
    for (const auto& m : mmethods) {
      for (const auto& sw : physics_sweeps) {
        Scene s = with_mol(base, m, cells, base.solver.rtol);
        s.material = variants[sw.variant].mat;
        s.solver.mol_max_steps = opt.mol_step_budget;
        rjobs.push_back({"mol", m, sw.parameter, sw.value, sw.variant, s, {}});
      }
      for (double tol : stols) {
        Scene s = with_mol(base, m, cells, tol);
        s.solver.mol_max_steps = opt.mol_step_budget;
        rjobs.push_back({"mol", m, "rtol", tol, 0, s, {}});
      }
    }
  }
  for (auto& j : rjobs)
    tasks.push_back({fmt::format("rod {} {} {}={:g}", j.solver, j.method, j.parameter, j.value), [&, rj = &j] {
                       rj->out = run_rod_safely(rj->scene);
                       return short_status(rj->out.failed, rj->out.message);
                     }});
  run_tasks(tasks, opt.jobs, opt.progress);

  auto classify = [&](StabilityRow& r, bool failed, const std::string& msg, double err, bool have_ref,
                      const std::string& ref_what) {
    if (failed) {
      r.outcome = "failed";
      r.message = msg;
    } else if (!have_ref || std::isnan(err)) {
      r.outcome = "ok";
      r.message = "finite; no converged reference to measure the error (" + ref_what + ")";
    } else {
      r.error = err;
      r.outcome = err > opt.band ? "inaccurate" : "ok";
      r.message = fmt::format("error {:.3g} against {}", err, ref_what);
    }
  };
  std::vector<StabilityRow> rows;
  for (const auto& j : pjobs) {
    StabilityRow r;
    r.level = "point";
    r.solver = "point";
    r.method = j.method;
    r.parameter = j.parameter;
    r.value = j.value;
    const PathOut& ref = pref[j.variant];
    classify(r, j.out.failed, j.out.message, path_error(j.out, ref), !ref.failed, pref_what[j.variant]);
    if (!j.out.failed) {
      r.cpu_s = j.out.cpu_best;
      r.rhs_evals = static_cast<double>(j.out.stats.rhs_evals);
      r.steps = static_cast<double>(j.out.stats.steps);
    }
    rows.push_back(r);
  }
  for (const auto& j : rjobs) {
    StabilityRow r;
    r.level = "rod";
    r.solver = j.solver;
    r.method = j.method;
    r.parameter = j.parameter;
    r.value = j.value;
    const RodOut& ref = j.solver == "mpm" ? mpm_ref : mol_ref[j.variant];
    const std::string what = j.solver == "mpm" ? (mpm_ref.failed ? "mpm cfl 0.1 failed: " + mpm_ref.message
                                                                 : fmt::format("mpm cfl 0.1, {} cells", cells))
                                               : mol_ref_what[j.variant];
    const double err = j.out.failed || ref.failed ? kNaN : rod_error(j.out.r, ref.r, j.scene).total();
    classify(r, j.out.failed, j.out.message, err, !ref.failed, what);
    r.cpu_s = j.out.cpu;
    if (!j.out.failed) {
      r.rhs_evals = rod_rhs(j.out.r);
      r.steps = stat(j.out.r, "steps");
    }
    rows.push_back(r);
  }
  write_stability_csv(stage.file("stability.csv"), rows);
  plot(stage, "stability", opt, notes);
  return rows;
}

}  // namespace smawave::io
