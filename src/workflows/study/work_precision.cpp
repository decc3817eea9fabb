// The work-precision study (include/smawave/workflows/study.hpp): error against cost, point
// integrators across tolerances and macro steps, rod solvers across tolerances and cells.
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "smawave/analysis/metrics.hpp"
#include "smawave/io/output.hpp"
#include "smawave/rod/mol.hpp"
#include "internal.hpp"

namespace smawave::workflows {

namespace {

using namespace study;

// The sweeps, from the options or the short / --full defaults.
struct Sweeps {
  std::vector<std::string> pmethods, mmethods;
  std::vector<double> tols, steps, rtols;
  std::vector<int> cells;
  int repeats = 0, base_cells = 0, ref_cells = 0;
  double base_rtol = 0.0, dt_ref = 0.0;
  double macro_step = 0.0;  // s, dt of the adaptive point runs
};

Sweeps sweeps_of(const StudyOptions& opt) {
  const bool full = opt.full;
  Sweeps w;
  w.pmethods = or_all(opt.point_methods, point_integrator_names());
  w.mmethods = or_all(opt.mol_methods, mol_integrator_names());
  w.tols = pick(opt.tolerances, {1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10},
                {1e-2, 3e-3, 1e-3, 3e-4, 1e-4, 3e-5, 1e-5, 3e-6, 1e-6, 3e-7, 1e-7, 3e-8, 1e-8, 3e-9, 1e-9, 3e-10, 1e-10},
                full);
  w.steps = pick(opt.macro_steps, {1e-6, 5e-7, 2e-7, 1e-7, 5e-8, 2e-8, 1e-8},
                 {1e-6, 5e-7, 2e-7, 1e-7, 5e-8, 2e-8, 1e-8, 5e-9, 2e-9, 1e-9}, full);
  w.repeats = opt.repeats > 0 ? opt.repeats : (full ? 5 : 3);
  w.macro_step = opt.macro_step;
  w.dt_ref = opt.macro_step;
  for (double dt : w.steps) w.dt_ref = std::min(w.dt_ref, dt);
  w.cells = pick(opt.rod_cells, {50, 100, 200}, {50, 100, 200, 400, 800}, full);
  w.rtols = pick(opt.rod_tolerances, {1e-3, 1e-5, 1e-7}, {1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8}, full);
  w.base_cells = opt.base_cells > 0 ? opt.base_cells : (full ? 200 : 100);
  w.base_rtol = opt.base_rtol > 0.0 ? opt.base_rtol : (full ? 1e-6 : 1e-5);
  int finest = w.base_cells;
  for (int c : w.cells) finest = std::max(finest, c);
  w.ref_cells = opt.reference_cells > 0 ? opt.reference_cells : 2 * finest;
  return w;
}

// A point method of the study: an integrator of the registry with its options, on the path
// (points = 1) or on the multi-point problem of that path (batch_rates), batched or per point.
struct PointVariant {
  std::string integrator, label;  // label: the CSV's method ("arkode-dirk (batched)")
  PointIntegratorOptions base;
  int points = 1;
};

inline constexpr int kBatchPoints = 8;
// The cheap L-stable ARKODE tables the study sets beside each DIRK integrator's default.
const std::vector<std::string> kCheapTables = {"ARKODE_ESDIRK325L2SA_5_2_3", "ARKODE_ESDIRK324L2SA_4_2_3"};

// Each method as it is; a batchable adaptive one also batched and per point on kBatchPoints
// points; a DIRK one also with each cheap table the ARKODE table list holds, on the path and
// batched on the multi-point problem.
std::vector<PointVariant> point_variants(const std::vector<std::string>& methods) {
  std::vector<PointVariant> out;
  const auto& dirk_tables = arkode_table_names(true);
  for (const auto& m : methods) {
    out.push_back({m, m, {}, 1});
    const PointTraits& t = traits(m);
    if (t.batchable && t.adaptive && !t.fixed_step) {
      PointIntegratorOptions b;
      b.batch = true;
      out.push_back({m, m + " (batched)", b, kBatchPoints});
      out.push_back({m, m + " (per point)", {}, kBatchPoints});
    }
    if (t.tables != ButcherFamily::dirk) continue;
    for (const auto& table : kCheapTables) {
      if (std::find(dirk_tables.begin(), dirk_tables.end(), table) == dirk_tables.end()) continue;
      PointIntegratorOptions b;
      b.butcher_table = table;
      const std::string label = fmt::format("{} {}", m, table.substr(table.find('_') + 1));
      out.push_back({m, label, b, 1});
      if (!t.batchable) continue;
      b.batch = true;  // the rod's use of a cheap table: batched, against the default table batched
      out.push_back({m, label + " (batched)", b, kBatchPoints});
    }
  }
  return out;
}

struct PointJob {
  std::size_t problem;
  std::size_t variant;
  std::string sweep, setting;
  double tol, dt;
  PathOut out;
};
struct RodJob {
  RodSolver solver;
  std::string method;
  int cells;
  double rtol;
  Scene scene;  // made and checked at planning: a bad setting is an InputError before any run
  RodOut out;
};
struct RodRowSpec {
  std::size_t job;
  std::string sweep;
};

// Everything the study runs, and the results the tasks fill in (sized before any task exists:
// the tasks hold references into these vectors).
struct Plan {
  Sweeps w;
  std::vector<PointProblem> problems;
  std::vector<PointVariant> variants;
  std::vector<PathOut> point_ref;
  std::vector<std::string> point_ref_what;
  // Per problem, the references of the kBatchPoints points of its multi-point problem (empty
  // when no variant has more than one point).
  std::vector<std::vector<PathOut>> batch_ref;
  std::vector<std::vector<std::string>> batch_ref_what;
  Scene base, rod_ref_scene;
  RodOut rod_ref;
  std::string rod_ref_what;
  std::vector<PointJob> pjobs;
  std::vector<RodJob> rjobs;  // deduplicated: the base point is shared by the two MOL sweeps
  std::vector<RodRowSpec> rrows;

  void add_rod(RodSolver solver, const std::string& method, int c, double rtol, const std::string& sweep) {
    std::size_t k = 0;
    while (k < rjobs.size() &&
           !(rjobs[k].solver == solver && rjobs[k].method == method && rjobs[k].cells == c && rjobs[k].rtol == rtol))
      ++k;
    if (k == rjobs.size())
      rjobs.push_back({solver, method, c, rtol,
                       solver == RodSolver::mol ? with_mol(base, method, c, rtol) : with_mpm(base, method, c), {}});
    rrows.push_back({k, sweep});
  }
};

// Point problems (loaded here, not in the threads): the options' cases or Fig. 8 and Fig. 16.
std::vector<PointProblem> point_problems(const StudyOptions& opt) {
  std::vector<std::string> files = opt.point_cases;
  if (files.empty())
    files = {(io::source_dir() / "cases" / "fig08_backbone.toml").string(),
             (io::source_dir() / "cases" / "fig16_rate_3000.toml").string()};
  std::vector<PointProblem> out;
  for (const auto& f : files) out.push_back(point_problem(io::load_case(f).scene, opt.point_strain_max));
  return out;
}

void plan_runs(Plan& p, bool do_rod) {
  const Sweeps& w = p.w;
  p.variants = point_variants(w.pmethods);
  const bool multi = std::any_of(p.variants.begin(), p.variants.end(), [](const auto& v) { return v.points > 1; });
  p.batch_ref.assign(p.problems.size(), std::vector<PathOut>(multi ? kBatchPoints : 0));
  p.batch_ref_what.assign(p.problems.size(), std::vector<std::string>(multi ? kBatchPoints : 0));
  for (std::size_t ip = 0; ip < p.problems.size(); ++ip)
    for (std::size_t iv = 0; iv < p.variants.size(); ++iv) {
      if (is_fixed_step(p.variants[iv].integrator)) {
        for (double dt : w.steps)
          p.pjobs.push_back({ip, iv, "step", fmt::format("dt={:g}us", dt * 1e6), PointIntegratorOptions{}.rtol, dt, {}});
      } else {
        for (double tol : w.tols) p.pjobs.push_back({ip, iv, "tolerance", tol_label(tol), tol, w.macro_step, {}});
      }
    }
  if (!do_rod) return;
  if (p.base.physics.elastic()) {
    p.rod_ref_scene = study_edit(p.base, [](Scene& e) {
      e.solver.rod = RodSolver::reference;
      e.solver.backbone = Backbone::rate_independent;  // elastic: the backbone is a line
    });
    p.rod_ref_what = "exact reference (run_reference)";
  } else {
    p.rod_ref_scene = with_mol(p.base, "imex", w.ref_cells, 1e-8);
    p.rod_ref_what = fmt::format("converged MOL (imex, {} cells, rtol 1e-8)", w.ref_cells);
  }
  for (const auto& m : w.mmethods) {
    for (double tol : w.rtols) p.add_rod(RodSolver::mol, m, w.base_cells, tol, "tolerance");
    for (int c : w.cells) p.add_rod(RodSolver::mol, m, c, w.base_rtol, "resolution");
  }
  for (const auto& m : w.pmethods)
    for (int c : w.cells) p.add_rod(RodSolver::mpm, m, c, 0.0, "resolution");
}

// The tasks: the references first (the longest runs start first), then every run.
std::vector<Task> tasks_of(Plan& p, bool do_rod) {
  std::vector<Task> tasks;
  for (std::size_t ip = 0; ip < p.problems.size(); ++ip)
    tasks.push_back({"point " + p.problems[ip].name + " reference", [&p, ip] {
                       p.point_ref[ip] = converged_path(p.problems[ip], p.w.dt_ref, 1e-12, p.point_ref_what[ip]);
                       return short_status(p.point_ref[ip].failed, p.point_ref_what[ip]);
                     }});
  if (do_rod)
    tasks.push_back({"rod " + p.base.name + " reference", [&p] {
                       p.rod_ref = run_rod_safely(p.rod_ref_scene);
                       return short_status(p.rod_ref.failed, p.rod_ref.message);
                     }});
  for (std::size_t ip = 0; ip < p.problems.size(); ++ip)
    for (std::size_t k = 0; k < p.batch_ref[ip].size(); ++k)
      tasks.push_back({fmt::format("point {} reference of point {}", p.problems[ip].name, k), [&p, ip, k] {
                         const double rate = batch_rates(p.problems[ip], kBatchPoints)[k];
                         p.batch_ref[ip][k] = converged_path(at_rate(p.problems[ip], rate), p.w.dt_ref, 1e-12,
                                                             p.batch_ref_what[ip][k]);
                         return short_status(p.batch_ref[ip][k].failed, p.batch_ref_what[ip][k]);
                       }});
  for (auto& j : p.pjobs) {
    const PointVariant& v = p.variants[j.variant];
    tasks.push_back({fmt::format("point {} {} {}", p.problems[j.problem].name, v.label, j.setting), [&p, &v, pj = &j] {
                       const PointProblem& pr = p.problems[pj->problem];
                       const auto o = point_options(v.base, pj->tol);
                       const auto rates = v.points > 1 ? batch_rates(pr, v.points) : std::vector<double>{};
                       pj->out = drive_path(pr, v.integrator, o, pj->dt, p.w.repeats, 0, rates);
                       return short_status(pj->out.failed, pj->out.message);
                     }});
  }
  for (auto& j : p.rjobs)
    tasks.push_back({j.solver == RodSolver::mol ? fmt::format("rod mol {} cells={} {}", j.method, j.cells, tol_label(j.rtol))
                                       : fmt::format("rod mpm {} cells={}", j.method, j.cells),
                     [rj = &j] {
                       rj->out = run_rod_safely(rj->scene);
                       return short_status(rj->out.failed, rj->out.message);
                     }});
  return tasks;
}

WorkPrecisionRow point_row(const Plan& p, const PointJob& j) {
  WorkPrecisionRow r;
  r.level = "point";
  r.problem = p.problems[j.problem].name;
  r.solver = "point";
  const bool multi = p.variants[j.variant].points > 1;
  r.method = p.variants[j.variant].label;
  r.sweep = j.sweep;
  r.setting = j.setting;
  r.tolerance = j.sweep == "tolerance" ? j.tol : kNaN;
  r.dt = j.dt;
  r.failed = j.out.failed;
  r.message = j.out.message;
  r.reference = multi ? fmt::format("own path of each of {} points at rates +-20 %: {}", kBatchPoints, p.batch_ref_what[j.problem][0])
                      : p.point_ref_what[j.problem];
  if (!r.failed) {
    r.error = multi ? path_error(j.out, p.batch_ref[j.problem]) : path_error(j.out, p.point_ref[j.problem]);
    r.cpu_s = j.out.cpu_best;
    r.updates = static_cast<double>(j.out.stats.calls);
    r.cpu_per_update = r.updates > 0 ? r.cpu_s / r.updates : kNaN;
    r.rhs_evals = static_cast<double>(j.out.stats.rhs_evals);
    r.steps = static_cast<double>(j.out.stats.steps);
    r.failures = failures_of(j.out.stats);
    if (std::isnan(r.error)) r.message = "no reference: " + r.reference;
  }
  return r;
}

WorkPrecisionRow rod_row(const Plan& p, const RodRowSpec& spec) {
  const RodJob& j = p.rjobs[spec.job];
  WorkPrecisionRow r;
  r.level = "rod";
  r.problem = p.base.name;
  r.solver = name_of(j.solver);
  r.method = j.method;
  r.sweep = spec.sweep;
  r.cells = j.cells;
  r.setting = spec.sweep == "tolerance" ? tol_label(j.rtol) : fmt::format("cells={}", j.cells);
  r.tolerance = j.solver == RodSolver::mol ? j.rtol : kNaN;
  r.failed = j.out.failed;
  r.message = j.out.message;
  r.reference = p.rod_ref.failed ? "none: " + p.rod_ref.message : p.rod_ref_what;
  r.cpu_s = j.out.cpu;
  if (r.failed) return r;
  const auto& res = j.out.r;
  r.dt = j.solver == RodSolver::mpm ? stat(res, "dt_s") : kNaN;
  if (!p.rod_ref.failed) {
    const analysis::RodError e = analysis::rod_error(res, p.rod_ref.r, p.base);
    r.error_arrival = e.arrival;
    r.error_profile = e.profile;
    r.error = e.total();
  } else {
    r.error = r.error_arrival = r.error_profile = kNaN;
  }
  r.updates = rod_updates(res, j.solver);
  r.cpu_per_update = r.updates > 0 ? r.cpu_s / r.updates : kNaN;
  r.rhs_evals = rod_rhs(res, j.solver);
  r.steps = stat(res, "steps");
  r.failures = stat(res, "err_test_fails") + stat(res, "nonlin_conv_fails") + stat(res, "point_error_test_fails") +
               stat(res, "point_conv_fails") + stat(res, "point_not_converged");
  return r;
}

}  // namespace

std::vector<WorkPrecisionRow> study_work_precision(const io::LoadedCase& lc, const StudyOptions& opt,
                                                   const io::OutputStage& stage, std::vector<std::string>& notes) {
  const Levels lv = levels(lc, opt, notes);
  Plan p;
  p.w = sweeps_of(opt);
  if (lv.point) p.problems = point_problems(opt);
  p.point_ref.resize(p.problems.size());
  p.point_ref_what.resize(p.problems.size());
  p.base = study_scene(lc.scene);
  plan_runs(p, lv.rod);
  std::vector<Task> tasks = tasks_of(p, lv.rod);
  run_tasks(tasks, opt.jobs, opt.progress);

  std::vector<WorkPrecisionRow> rows;
  for (const auto& j : p.pjobs) rows.push_back(point_row(p, j));
  for (const auto& spec : p.rrows) rows.push_back(rod_row(p, spec));
  if (lv.rod && p.rod_ref.failed) notes.push_back("study: the rod reference failed: " + p.rod_ref.message);
  for (std::size_t ip = 0; ip < p.problems.size(); ++ip) {
    if (p.point_ref[ip].failed) notes.push_back("study: the point reference failed: " + p.point_ref_what[ip]);
    for (std::size_t k = 0; k < p.batch_ref[ip].size(); ++k)
      if (p.batch_ref[ip][k].failed)
        notes.push_back(fmt::format("study: the reference of point {} failed: {}", k, p.batch_ref_what[ip][k]));
  }

  write_work_precision_csv(stage.file("work_precision.csv"), rows);
  plot(stage, "work-precision", opt);
  return rows;
}

}  // namespace smawave::workflows
