#pragma once
// Inside the studies (src/workflows/study/): the runs they make (a point path, a rod run), the
// scenes they vary, the task list, and the helpers the two studies share. The errors themselves
// are measured by analysis/metrics.hpp.
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "smawave/config/case.hpp"
#include "smawave/core/result.hpp"
#include "smawave/point/integrator.hpp"
#include "smawave/rod/run.hpp"
#include "smawave/workflows/study.hpp"

namespace smawave::workflows::study {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

template <class T>
std::vector<T> pick(const std::optional<std::vector<T>>& given, std::vector<T> short_default,
                    std::vector<T> full_default, bool full) {
  if (given) return *given;
  return full ? std::move(full_default) : std::move(short_default);
}

std::string num(double v);  // "%.6g", "" for NaN or infinity, no -0
std::string tol_label(double tol);  // "rtol=1e-06"
std::vector<std::string> or_all(const std::vector<std::string>& given, const std::vector<std::string>& all);

// The message of any failure of a run, with the solver's own diagnosis.
std::string failure_message(const std::exception_ptr& ep);
std::string short_status(bool failed, const std::string& message);

// Traits of the point integrators the studies need, read from the point registry's table.
bool is_fixed_step(const std::string& method);
bool is_arkode(const std::string& method);
const PointTraits& traits(const std::string& method);

// The runs of a study on the project's task pool (core/task_pool.hpp), with progress on stdout.
struct Task {
  std::string label;
  std::function<std::string()> run;  // returns a short status ("ok", "failed: ..."); never throws
};
void run_tasks(std::vector<Task>& tasks, int jobs, bool progress);

// Which levels a study runs (--level), checked; a case without a [loading] history has no rod level.
struct Levels {
  bool point = true, rod = true;
};
Levels levels(const io::LoadedCase& lc, const StudyOptions& opt, std::vector<std::string>& notes);
void plot(const io::OutputStage& stage, const std::string& kind, const StudyOptions& opt);

// Point level: a strain path driven by advance() calls of a macro step.
struct PointProblem {
  std::string name;
  MaterialParams material;
  Physics physics;
  double eps_dot = 0.0;  // signed, 1/s
  double t_end = 0.0;    // s
};
PointProblem point_problem(const Scene& s, double strain_max_override);
// base with rtol, atol scaled with it.
PointIntegratorOptions point_options(const PointIntegratorOptions& base, double rtol);
// A multi-point problem: n points of the path at strain rates spread +-20 % around its rate
// (as tests/point/test_batch.cpp), over the path's duration; at_rate: the path of one of them.
std::vector<double> batch_rates(const PointProblem& p, int n);
PointProblem at_rate(const PointProblem& p, double eps_dot);

struct PathOut {
  bool failed = false;
  std::string message;
  double dt = 0.0;
  int points = 1;               // > 1: a multi-point run (drive_path's rates)
  std::vector<double> stress;  // at the end of each macro step, point-major
  PointStats stats;
  double cpu_best = 0.0;  // s, thread CPU of the whole path, best of the repeats
};
PathOut drive_path(const PointProblem& p, const std::string& method, const PointIntegratorOptions& o, double dt,
                   int repeats, long step_budget, const std::vector<double>& rates = {});
// analysis::path_error of two paths; NaN when either failed. With refs (one per point of a
// multi-point run): the worst point against its own reference.
double path_error(const PathOut& run, const PathOut& ref);
double path_error(const PathOut& run, const std::vector<PathOut>& refs);
// A tightly converged path (the chain of tight settings in point.cpp); `what` says which.
PathOut converged_path(const PointProblem& p, double dt_ref, double rtol, std::string& what);
double failures_of(const PointStats& s);

// Rod level.
struct RodOut {
  bool failed = false;
  std::string message;
  RodResult r;  // gauges and profiles only
  double cpu = 0.0;  // s, thread CPU of the run
};
RodOut run_rod_safely(const Scene& s);
double stat(const RodResult& r, const std::string& key);
// The right-hand sides and the point or cell updates of a rod run, from the statistics of its solver.
double rod_rhs(const RodResult& r, RodSolver solver);
double rod_updates(const RodResult& r, RodSolver solver);
// analysis::rod_error(run, ref, s).total(); NaN when either failed.
double rod_error_total(const RodOut& run, const RodOut& ref, const Scene& s);

// The scene a study run uses: the case with a final profile and gauges, no plots.
Scene study_scene(const Scene& base);
// The case's scene edited in code and checked as a loaded one is (config::edit_scene); `more`
// are a study's further edits of the same scene.
using config::SceneEdit;
Scene study_edit(const Scene& base, const SceneEdit& edit);
Scene with_mol(const Scene& base, const std::string& integ, int cells, double rtol, const SceneEdit& more = {});
Scene with_mpm(const Scene& base, const std::string& point_integ, int cells, const SceneEdit& more = {});

}  // namespace smawave::workflows::study
