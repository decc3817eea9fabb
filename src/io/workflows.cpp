// The typed workflows (include/smawave/io/workflows.hpp): solve and measure, no files.
#include "smawave/io/workflows.hpp"

#include <chrono>

#include "smawave/analysis/fronts.hpp"
#include "smawave/analysis/resolution.hpp"
#include "smawave/core/error.hpp"
#include "smawave/io/budget.hpp"
#include "smawave/rod/run.hpp"

namespace smawave::io {

RodResult run(const Scene& s, FieldSink* fields) {
  if (s.loading.history.empty())
    throw InputError(s.source, "loading.times_ms", "", "missing required key (a rod scene needs a [loading] history)");
  check_budget(s, RunKind::rod);
  const auto t0 = std::chrono::steady_clock::now();
  RodResult r = run_rod(s, fields);
  const double cpu = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!r.stats.count("wall_s")) r.stats["wall_s"] = cpu;
  if (r.solver != "reference" && r.waves.empty() && !r.xt.t.empty()) r.waves = measure_waves(r.xt, s);
  if (r.solver != "reference") flag_unresolved(r.waves, s);
  if (!r.reflection.present && !r.xt.t.empty()) r.reflection = measure_reflection(r.xt, r.waves, s);
  return r;
}

PointOutput point(const Scene& s) {
  check_budget(s, RunKind::point);
  Model1D model(s.material, s.physics);
  auto integ = make_point_integrator(s.solver.point_integrator, model, s.solver.point);
  PointPath path;
  path.control = s.point.control;
  path.strain_rate = s.point.strain_rate;
  path.strain_max = s.point.strain_max;
  path.stress_max = s.point.stress_max;
  path.unload = s.point.unload;
  path.samples = s.point.samples;
  PointOutput out;
  out.rows = drive_point(model, *integ, path, s.rod.density);
  out.integrator = std::string(integ->name());
  out.stats = integ->stats();
  return out;
}

std::map<std::string, double> point_stats_map(const PointStats& st) {
  return {{"calls", st.calls},
          {"elastic_skips", st.elastic_skips},
          {"steps", st.steps},
          {"rhs_evals", st.rhs_evals},
          {"jac_evals", st.jac_evals},
          {"nonlin_iters", st.nonlin_iters},
          {"error_test_fails", st.error_test_fails},
          {"conv_fails", st.conv_fails},
          {"not_converged", st.not_converged}};
}

}  // namespace smawave::io
