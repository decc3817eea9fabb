// Running the validation suite: every (scene, solver) job on the task pool, each solved and
// measured once (workflows::run with the cross-correlation), then every scene's jobs compared
// (analysis::compare), the error table built and the outputs written.
#include <optional>

#include <fmt/format.h>

#include "smawave/core/clock.hpp"
#include "smawave/core/error.hpp"
#include "smawave/core/task_pool.hpp"
#include "smawave/io/run_files.hpp"
#include "smawave/reference/reference.hpp"
#include "smawave/workflows/run.hpp"
#include "internal.hpp"

namespace smawave::workflows {
namespace fs = std::filesystem;

namespace {

using detail::Job;

// One job: solve and measure, write its run into top/<scene>/<solver>/ (when top is given).
// A failure is recorded in `out`, never thrown.
void run_job(const Job& job, const io::OutputStage* top, const io::RunInfo& info, JobResult& out) {
  const double t0 = wall_seconds();
  out.scene = job.scene->name;
  out.solver = job.solver;
  out.reference = reference_validity(job.lc.scene).why;
  out.resolved = job.lc.scene;
  try {
    std::optional<io::OutputStage> js;
    if (top) js.emplace(top->dir() / job.scene->name / job.solver);
    analysis::MeasureOptions what;
    what.xcorr = true;
    RunOutput r = run(job.lc.scene, nullptr, what);
    out.result = std::move(r.result);
    out.measured = std::move(r.measured);
    if (js) {
      io::write_run(job.lc, out.result, out.measured, *js);
      io::RunInfo ri = info;
      ri.command = "validate";
      ri.wall_s = wall_seconds() - t0;
      io::write_manifest(js->file("manifest.json"), job.lc, ri);
      js->commit();
    }
    out.status = "ok";
    out.message = detail::join(out.result.notes, "; ");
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
  out.wall_s = wall_seconds() - t0;
}

// The pool's line for a finished job.
std::string job_line(const Job& job, const JobResult& r) {
  if (r.status == "ok")
    return fmt::format("  {:<28} {:<9} ok     {:7.1f} s  {} waves", job.scene->name, job.solver, r.wall_s,
                       r.measured.waves.size());
  std::string msg = r.message;
  if (msg.size() > 160) msg = msg.substr(0, 157) + "...";
  return fmt::format("  {:<28} {:<9} {:<6} {:7.1f} s  {}", job.scene->name, job.solver, r.status, r.wall_s, msg);
}

void write_outputs(const Suite& suite, const ValidateOptions& opt, const io::OutputStage& stage,
                   const std::vector<Job>& jobs, ValidationReport& rep,
                   double t_start) {
  write_errors_csv(stage.file("errors.csv"), rep.rows);
  detail::write_suite_json(stage.file("suite.json"), suite, jobs, rep.jobs, opt.full);
  if (opt.plots) {
    std::string note;
    io::run_plot_script("../validation/plot_validation.py", {stage.dir().string()}, note);  // recorded in figure_log()
  }
  rep.wall_s = wall_seconds() - t_start;
  write_report_md(stage.file("report.md"), suite, rep, opt.full);
  write_report_tex(stage.file("report.tex"), rep.rows);
}

}  // namespace

// Whose waves key a scene's rows (docs/validation.md): the exact reference where it ran, else the
// MOL rod, else the MPM rod.
constexpr RodSolver kKeyPreference[] = {RodSolver::reference, RodSolver::mol, RodSolver::mpm};

std::string key_solver(const std::vector<const JobResult*>& scene_jobs) {
  for (const RodSolver id : kKeyPreference)
    for (const JobResult* j : scene_jobs)
      if (j->solver == name_of(id) && j->status == "ok") return j->solver;
  return "";
}

std::vector<analysis::Comparison> compare_jobs(const Suite& suite, const std::vector<JobResult>& jobs) {
  std::vector<analysis::Comparison> out;
  for (const auto& sc : suite.scenes) {
    std::vector<const JobResult*> mine;
    for (const auto& j : jobs)
      if (j.scene == sc.name) mine.push_back(&j);
    std::vector<analysis::RunView> runs;
    for (const auto& s : detail::kSuiteSolvers)
      for (const JobResult* j : mine)
        if (j->solver == s && j->status == "ok") runs.push_back({s, &j->result, &j->measured});
    const std::string key = key_solver(mine);
    out.push_back(key.empty() ? analysis::Comparison{} : analysis::compare(runs, key, suite.tol.min_jump_rel));
    out.back().key = key;
  }
  return out;
}

ValidationReport run_validation(const Suite& suite, const ValidateOptions& opt, const io::OutputStage& stage) {
  return validate(suite, opt, &stage);
}

ValidationReport validate(const Suite& suite, const ValidateOptions& opt, const io::OutputStage* stage) {
  // Load every job's case first: bad input stops the suite before anything runs.
  const std::vector<Job> jobs = detail::plan_jobs(suite, opt);
  if (stage)
    for (const auto& sc : suite.scenes) fs::create_directories(stage->dir() / sc.name);

  ValidationReport rep;
  rep.jobs.resize(jobs.size());
  rep.command_line = detail::join(opt.info.argv, " ");
  const double t_start = wall_seconds();
  TaskPoolOptions po;
  po.term = opt.term;
  po.bar = opt.progress;
  po.header = fmt::format("{} ({} resolution)", suite.title, opt.full ? "full" : "default");
  po.unit = "jobs";
  run_task_pool(
      jobs.size(), opt.jobs, [&](std::size_t i) { return jobs[i].scene->name + "/" + jobs[i].solver; },
      [&](std::size_t i) {
        run_job(jobs[i], stage, opt.info, rep.jobs[i]);
        return job_line(jobs[i], rep.jobs[i]);
      },
      po);

  rep.compared = compare_jobs(suite, rep.jobs);
  rep.rows = build_rows(suite, rep.jobs, rep.compared, opt.full);
  for (const auto& r : rep.rows)
    if (r.pass) {
      ++rep.bands_checked;
      rep.bands_failed += !*r.pass;
    }
  if (!stage) {
    rep.wall_s = wall_seconds() - t_start;
    return rep;
  }
  write_outputs(suite, opt, *stage, jobs, rep, t_start);
  return rep;
}

}  // namespace smawave::workflows
