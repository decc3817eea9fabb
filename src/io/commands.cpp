#include "smawave/io/commands.hpp"

#include <cmath>
#include <fstream>
#include <memory>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "smawave/core/error.hpp"
#include "smawave/core/units.hpp"
#include "smawave/io/fields_hdf5.hpp"
#include "smawave/io/workflows.hpp"


namespace smawave::io {

void write_run(const LoadedCase& lc, const RodResult& r, const OutputStage& stage) {
  write_profiles_csv(stage.file("profiles.csv"), r);
  write_gauges_csv(stage.file("gauges.csv"), r);
  write_xt_csv(stage.file("xt.csv"), r);
  write_summary_json(stage.file("summary.json"), r, lc.scene);
  write_stats_csv(stage.file("stats.csv"), r.stats);
  if (!r.sundials_stats_csv.empty()) {
    auto out = open_out(stage.file("sundials_stats.csv"));
    out << r.sundials_stats_csv;
  }
}

RodResult run_scene(const LoadedCase& lc, const OutputStage& stage, std::vector<std::string>& notes) {
  const Scene& s = lc.scene;
  // output.fields = "hdf5": the solver streams every snapshot into fields.h5 as it runs.
  std::unique_ptr<Hdf5FieldWriter> fields;
  // The writer creates fields.h5 at the solver's first snapshot, after io::run's budget check.
  if (s.output.fields == FieldFormat::hdf5)
    fields = std::make_unique<Hdf5FieldWriter>(stage.file("fields.h5"), stage.file("fields.xmf"), lc.resolved_toml);
  RodResult r = run(s, fields.get());
  if (fields) r.stats["field_snapshots"] = static_cast<double>(fields->snapshots());
  write_run(lc, r, stage);
  for (const auto& n : r.notes) notes.push_back(n);
  if (s.output.plots) {
    std::string note;
    run_plot_script("plot_run.py", {stage.dir().string(), (s.title.empty() ? s.name : s.title) + " (" + r.solver + ")"},
                    note);  // recorded in figure_log()
  }
  return r;
}

std::string run_point(const LoadedCase& lc, const OutputStage& stage, std::vector<std::string>& /*notes*/) {
  const Scene& s = lc.scene;
  const PointOutput p = point(s);
  auto out = open_out(stage.file("point.csv"));
  out << "time_ms,strain,stress_MPa,eps_tr,eps_p,n,R_MPa,stage,speed_m_per_s\n";
  for (const auto& r : p.rows)
    out << fmt::format("{:.8g},{:.8g},{:.8g},{:.8g},{:.8g},{:.6g},{:.6g},{},{:.6g}\n",
                       units::s_to_ms(finite(r.t, "point time")), clean(finite(r.strain, "point strain"), kTinyStrain),
                       clean(units::Pa_to_MPa(finite(r.stress, "point stress")), kTinyMPa),
                       clean(finite(r.eps_tr, "point eps_tr"), kTinyStrain), clean(finite(r.eps_p, "point eps_p"), kTinyStrain),
                       clean(finite(r.n, "point n"), kTinyStrain), clean(units::Pa_to_MPa(finite(r.R, "point R")), kTinyMPa),
                       stage_name(r.stage), finite(r.speed, "point speed"));
  out.close();
  const auto stats = point_stats_map(p.stats);
  write_json_file(stage.file("point_stats.json"),
                  nlohmann::json{{"integrator", p.integrator},
                                 {"calls", p.stats.calls},
                                 {"elastic_skips", p.stats.elastic_skips},
                                 {"steps", p.stats.steps},
                                 {"rhs_evals", p.stats.rhs_evals},
                                 {"jac_evals", p.stats.jac_evals},
                                 {"nonlin_iters", p.stats.nonlin_iters},
                                 {"error_test_fails", p.stats.error_test_fails},
                                 {"conv_fails", p.stats.conv_fails},
                                 {"not_converged", p.stats.not_converged}});
  if (s.output.plots) {
    std::string note;
    run_plot_script("plot_point.py", {stage.dir().string(), s.title.empty() ? s.name : s.title}, note);  // recorded in figure_log()
  }
  return p.integrator + " statistics:\n" + stats_table(stats);
}

void write_stats_csv(const std::filesystem::path& file, const std::map<std::string, double>& stats) {
  auto out = open_out(file);
  out << "name,value\n";
  for (const auto& [k, v] : stats) out << k << ',' << fmt::format("{:.10g}", finite(v, "statistic " + k)) << '\n';
}

std::string stats_table(const std::map<std::string, double>& stats) {
  std::string out;
  for (const auto& [k, v] : stats)
    out += v == std::floor(v) && std::abs(v) < 1e15 ? fmt::format("{:<30} = {:.0f}\n", k, v)
                                                    : fmt::format("{:<30} = {:.6g}\n", k, v);
  return out;
}

std::string run_statistics_text(const RodResult& r) {
  if (!r.sundials_stats_table.empty())
    return "SUNDIALS statistics (" + r.method + "):\n" + r.sundials_stats_table + "smawave counters:\n" +
           stats_table(r.stats);
  return r.solver + " statistics (" + r.method + "):\n" + stats_table(r.stats);
}

std::string wave_table_text(const RodResult& r) {
  std::string out = fmt::format("{:<28} {:>10} {:>8} {:>11} {:>11} {:>9} {:>9}\n", "wave", "speed m/s", "+-",
                                "ahead MPa", "behind MPa", "born ms", "died ms");
  for (const auto& w : r.waves)
    out += fmt::format("{:<28} {:>10.1f} {:>8.1f} {:>11.1f} {:>11.1f} {:>9.4f} {:>9}\n", w.kind, w.speed,
                       w.speed_stderr, units::Pa_to_MPa(w.stress_ahead), units::Pa_to_MPa(w.stress_behind),
                       units::s_to_ms(w.born_t), w.died_t ? fmt::format("{:.4f}", units::s_to_ms(*w.died_t)) : "-") +
           (w.resolved ? "" : "  UNRESOLVED: " + w.unresolved_reason + "\n");
  if (r.reflection.present)
    out += fmt::format("reflection: incident {:.1f} MPa, increment {:.1f} MPa (eq. 72b: {:.1f}, eq. 74: {:.1f})\n",
                       units::Pa_to_MPa(r.reflection.incident), units::Pa_to_MPa(r.reflection.reflected_increment),
                       units::Pa_to_MPa(r.reflection.eq72b), units::Pa_to_MPa(r.reflection.eq74));
  return out;
}

}  // namespace smawave::io
