// What the two studies share: the task list on the project's task pool, failure messages, the
// levels of a study, the plots, and the CSV writers.
#include <cmath>

#include <fmt/format.h>

#include "smawave/core/clock.hpp"
#include "smawave/core/error.hpp"
#include "smawave/core/task_pool.hpp"
#include "smawave/core/text.hpp"
#include "internal.hpp"
#include "smawave/config/case.hpp"
#include "smawave/core/registry.hpp"

namespace smawave::workflows {
namespace fs = std::filesystem;

namespace study {

void run_tasks(std::vector<Task>& tasks, int jobs, bool progress) {
  TaskPoolOptions po;
  po.term = progress ? stdout : nullptr;
  po.header = "study";
  run_task_pool(
      tasks.size(), jobs, [&](std::size_t i) { return tasks[i].label; },
      [&](std::size_t i) {
        const double w0 = wall_seconds();
        std::string status = tasks[i].run();
        if (status.size() > 90) status = status.substr(0, 87) + "...";
        const double w = wall_seconds() - w0;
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

// Traits from the point integrator registry (point/integrator.hpp).
const PointTraits& traits(const std::string& method) {
  return point_integrator_entry(id_of(point_integrators(), method, "solver.point_integrator")).traits;
}
bool is_fixed_step(const std::string& method) { return traits(method).fixed_step; }
bool is_arkode(const std::string& method) { return traits(method).package == SundialsPackage::arkode; }

namespace {
bool has_rod(const Scene& s) { return !s.loading.history.empty(); }
}  // namespace

// Which levels a study runs (--level), checked; a case without a [loading] history has no rod level.
Levels levels(const io::LoadedCase& lc, const StudyOptions& opt, std::vector<std::string>& notes) {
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


void plot(const io::OutputStage& stage, const std::string& kind, const StudyOptions& opt) {
  if (!opt.plots) return;
  std::string note;
  io::run_plot_script("plot_study.py", {stage.dir().string(), kind}, note);  // recorded in figure_log()
}

}  // namespace study

using study::num;

void write_work_precision_csv(const fs::path& file, const std::vector<WorkPrecisionRow>& rows) {
  auto out = io::open_out(file);
  out << "level,problem,solver,method,sweep,setting,tolerance,dt_s,cells,outcome,error,error_arrival,"
         "error_profile,cpu_s,cpu_per_update_s,updates,rhs_evals,steps,failures,reference,message\n";
  for (const auto& r : rows)
    out << fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", r.level, csv_field(r.problem),
                       r.solver, r.method, r.sweep, csv_field(r.setting), num(r.tolerance), num(r.dt),
                       r.cells > 0 ? std::to_string(r.cells) : "", r.failed ? "failed" : "ok",
                       r.failed ? "" : num(r.error), r.failed ? "" : num(r.error_arrival),
                       r.failed ? "" : num(r.error_profile), num(r.cpu_s), num(r.cpu_per_update), num(r.updates),
                       num(r.rhs_evals), num(r.steps), num(r.failures), csv_field(r.reference), csv_field(r.message));
}

void write_stability_csv(const fs::path& file, const std::vector<StabilityRow>& rows) {
  auto out = io::open_out(file);
  out << "level,solver,method,parameter,value,outcome,error,cpu_s,rhs_evals,steps,message\n";
  for (const auto& r : rows)
    out << fmt::format("{},{},{},{},{},{},{},{},{},{},{}\n", r.level, r.solver, r.method, r.parameter, num(r.value),
                       r.outcome, r.error >= 0.0 ? num(r.error) : "", num(r.cpu_s), num(r.rhs_evals), num(r.steps),
                       csv_field(r.message));
}

}  // namespace smawave::workflows
