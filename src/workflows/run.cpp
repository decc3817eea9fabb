// The run and point workflows (include/smawave/workflows/run.hpp).
#include "smawave/workflows/run.hpp"

#include <memory>

#include "smawave/core/clock.hpp"
#include "smawave/core/error.hpp"
#include "smawave/io/budget.hpp"
#include "smawave/io/fields_hdf5.hpp"
#include "smawave/io/run_files.hpp"
#include "smawave/rod/run.hpp"

namespace smawave::workflows {

RunOutput run(const Scene& s, FieldSink* fields, const analysis::MeasureOptions& what) {
  if (s.loading.history.empty())
    throw InputError(s.source, "loading.times_ms", "", "missing required key (a rod scene needs a [loading] history)");
  io::check_budget(s, io::RunKind::rod);
  const double w0 = wall_seconds();
  RunOutput out;
  out.result = run_rod(s, fields);
  const double wall = wall_seconds() - w0;
  if (!out.result.stats.count("wall_s")) out.result.stats["wall_s"] = wall;
  out.measured = analysis::measure(out.result, s, what);
  return out;
}

RunOutput run_scene(const io::LoadedCase& lc, const io::OutputStage& stage, std::vector<std::string>& notes) {
  const Scene& s = lc.scene;
  // output.fields = "hdf5": the solver streams every snapshot into fields.h5 as it runs.
  std::unique_ptr<io::Hdf5FieldWriter> fields;
  // The writer creates fields.h5 at the solver's first snapshot, after run()'s budget check.
  if (s.output.fields == FieldFormat::hdf5)
    fields = std::make_unique<io::Hdf5FieldWriter>(stage.file("fields.h5"), stage.file("fields.xmf"), lc.resolved_toml);
  RunOutput r = run(s, fields.get());
  if (fields) r.result.stats["field_snapshots"] = static_cast<double>(fields->snapshots());
  io::write_run(lc, r.result, r.measured, stage);
  for (const auto& n : r.result.notes) notes.push_back(n);
  if (s.output.plots) {
    std::string note;
    io::run_plot_script("plot_run.py",
                        {stage.dir().string(), (s.title.empty() ? s.name : s.title) + " (" + r.result.solver + ")"},
                        note);  // recorded in figure_log()
  }
  return r;
}

PointOutput point(const Scene& s) {
  io::check_budget(s, io::RunKind::point);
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

std::string run_point(const io::LoadedCase& lc, const io::OutputStage& stage, std::vector<std::string>& /*notes*/) {
  const Scene& s = lc.scene;
  const PointOutput p = point(s);
  io::write_point_csv(stage.file("point.csv"), p.rows);
  io::write_point_stats_json(stage.file("point_stats.json"), p.integrator, p.stats);
  if (s.output.plots) {
    std::string note;
    io::run_plot_script("plot_point.py", {stage.dir().string(), s.title.empty() ? s.name : s.title},
                        note);  // recorded in figure_log()
  }
  return p.integrator + " statistics:\n" + io::stats_table(io::point_stats_map(p.stats));
}

}  // namespace smawave::workflows
