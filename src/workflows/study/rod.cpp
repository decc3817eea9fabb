// The rod level of the studies: a rod run that never throws (a failure is a result), its
// counters, and the scene variants the sweeps make.
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "smawave/analysis/metrics.hpp"
#include "smawave/config/case.hpp"
#include "smawave/core/clock.hpp"
#include "smawave/core/error.hpp"
#include "smawave/rod/run.hpp"
#include "internal.hpp"
#include "smawave/core/registry.hpp"

namespace smawave::workflows::study {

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

double rod_rhs(const RodResult& r, RodSolver solver) {
  if (solver == RodSolver::mpm) return stat(r, "point_rhs_evals");
  return stat(r, "rhs_explicit") + stat(r, "rhs_implicit");
}
double rod_updates(const RodResult& r, RodSolver solver) {
  return solver == RodSolver::mpm ? stat(r, "particle_updates") : stat(r, "cell_updates");
}

double rod_error_total(const RodOut& run, const RodOut& ref, const Scene& s) {
  if (run.failed || ref.failed) return kNaN;
  return analysis::rod_error(run.r, ref.r, s).total();
}

// Every scene a study makes is its case's scene edited through config::edit_scene, so that a
// study's cells, tolerances or integrators are checked exactly as the case file's values are (a
// bad one is an InputError naming the key), never a solver's InternalError.
Scene study_edit(const Scene& base, const SceneEdit& edit) { return config::edit_scene(base, edit, "study"); }

// The scene a study run uses: the case with a final profile and gauges, no plots.
Scene study_scene(const Scene& base) {
  return study_edit(base, [](Scene& s) {
    s.output.plots = false;
    s.output.profile_times = {s.output.end_time};
    s.output.profile_points = 0;
    if (s.output.gauges.empty()) s.output.gauges = {0.75 * s.rod.length, 0.5 * s.rod.length, 0.25 * s.rod.length};
  });
}

Scene with_mol(const Scene& base, const std::string& integ, int cells, double rtol, const SceneEdit& more) {
  return study_edit(base, [&](Scene& s) {
    const double ratio = s.solver.rtol > 0.0 ? s.solver.atol / s.solver.rtol : 1e-3;
    s.solver.rod = RodSolver::mol;
    s.solver.mol_integrator = id_of(mol_integrators(), integ, "solver.mol_integrator");
    s.rod.cells = cells;
    s.solver.rtol = rtol;
    s.solver.atol = rtol * ratio;
    if (more) more(s);
  });
}

Scene with_mpm(const Scene& base, const std::string& point_integ, int cells, const SceneEdit& more) {
  return study_edit(base, [&](Scene& s) {
    s.solver.rod = RodSolver::mpm;
    // The MPM rod caps its step at the x-t snapshot interval (auto: end_time / 300); the study
    // wants the step the CFL factor gives, so the snapshots (unused here) are made sparse.
    s.output.xt_interval = std::max(s.output.xt_interval, s.output.end_time / 15.0);
    s.solver.point_integrator = id_of(point_integrators(), point_integ, "solver.point_integrator");
    s.rod.cells = cells;
    if (more) more(s);
  });
}

}  // namespace smawave::workflows::study
