#pragma once
// The typed API of smawave's workflows: what `smawave run` and `smawave point` compute, with
// or without writing files. Data goes one way: the scene (io::load_case) -> the rod solver
// (fields and statistics) -> analysis::measure (once) -> the writers (io/run_files.hpp).
// The CLI, the Python module, the calibration and tests/install's consumer call these. Every
// input check of the CLI happens here too (budget, missing loading), with the same InputError;
// a solver failure is a SolverError.
//
//   auto lc = smawave::io::load_case("cases/fig10_three_wave.toml", {"solver.rod=\"mol\""});
//   smawave::workflows::RunOutput r = smawave::workflows::run(lc.scene);  // r.result, r.measured
//   auto p = smawave::workflows::point(smawave::io::load_case("cases/fig08_backbone.toml").scene);
#include <string>
#include <vector>

#include "smawave/analysis/measure.hpp"
#include "smawave/core/fields.hpp"
#include "smawave/core/result.hpp"
#include "smawave/io/case.hpp"
#include "smawave/io/output.hpp"
#include "smawave/point/driver.hpp"
#include "smawave/scene/scene.hpp"

namespace smawave::workflows {

// A rod run: what the solver returned and what was measured on it.
struct RunOutput {
  RodResult result;
  analysis::Measurements measured;
};

// Solve the scene with its [solver] rod and measure it once (analysis::measure with `what`).
// Checks the cost budget first ([limits]). result.stats["wall_s"] is the solve's wall time when
// the solver does not set it. With `fields`, the solver streams its full fields into it as it
// runs (output.fields; the CLI passes its HDF5 writer).
RunOutput run(const Scene& s, FieldSink* fields = nullptr, const analysis::MeasureOptions& what = {});

// `smawave run`: run(), then every output of a run into the stage (profiles.csv, gauges.csv,
// xt.csv, summary.json, stats, fields.h5 with output.fields = "hdf5", plots).
RunOutput run_scene(const io::LoadedCase& lc, const io::OutputStage& stage, std::vector<std::string>& notes);

// One material point through the scene's [point] path.
struct PointOutput {
  std::string integrator;       // the point integrator's name
  std::vector<PointRow> rows;   // SI (s, Pa); point.csv writes them in ms and MPa
  PointStats stats;
};
PointOutput point(const Scene& s);

// `smawave point`: point(), then point.csv, point_stats.json and plots. Returns the integrator's
// statistics as a table for the terminal.
std::string run_point(const io::LoadedCase& lc, const io::OutputStage& stage, std::vector<std::string>& notes);

}  // namespace smawave::workflows
