#pragma once
// The typed API of smawave's workflows: what `smawave run`, `smawave point` and
// `smawave validate` compute, without writing a file. The CLI calls these and then writes
// (io::run_scene, io::run_point, io::run_validation); the Python module calls them and hands
// the results to numpy. Every input check of the CLI happens here too (budget, missing
// loading), with the same InputError; a solver failure is a SolverError.
//
//   auto lc = smawave::io::load_case("cases/fig10_three_wave.toml", {"solver.rod=\"mol\""});
//   smawave::RodResult r = smawave::io::run(lc.scene);     // profiles, gauges, xt, waves, ...
//   smawave::io::PointOutput p = smawave::io::point(smawave::io::load_case("cases/fig08_backbone.toml").scene);
#include <map>
#include <string>
#include <vector>

#include "smawave/core/fields.hpp"
#include "smawave/core/result.hpp"
#include "smawave/io/validate.hpp"
#include "smawave/point/driver.hpp"
#include "smawave/scene/scene.hpp"

namespace smawave::io {

// Solve the scene with its [solver] rod and measure the wave table and the reflection (MPM,
// MOL; the reference's are exact). Checks the cost budget first ([limits]). stats["wall_s"] is
// the solve's wall time when the solver does not set it.
// With `fields`, the solver streams its full fields into it as it runs (output.fields; the CLI
// passes its HDF5 writer).
RodResult run(const Scene& s, FieldSink* fields = nullptr);

// One material point through the scene's [point] path.
struct PointOutput {
  std::string integrator;       // the point integrator's name
  std::vector<PointRow> rows;   // SI (s, Pa); point.csv writes them in ms and MPa
  PointStats stats;
};
PointOutput point(const Scene& s);
// The counters point_stats.json and the terminal show, by name.
std::map<std::string, double> point_stats_map(const PointStats& st);

// The validation suite's jobs and error table, without writing anything (stage == nullptr) or,
// as `smawave validate` does, with every output written into the stage. Bad input (a case that
// does not load with the suite's overrides) throws InputError before any job runs.
ValidationReport validate(const Suite& suite, const ValidateOptions& opt, const OutputStage* stage = nullptr);

}  // namespace smawave::io
