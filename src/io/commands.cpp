#include "smawave/io/commands.hpp"

#include <chrono>
#include <cmath>
#include <fstream>
#include <memory>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "smawave/analysis/fronts.hpp"
#include "smawave/analysis/resolution.hpp"
#include "smawave/core/error.hpp"
#include "smawave/core/units.hpp"
#include "smawave/io/budget.hpp"
#include "smawave/io/fields_hdf5.hpp"
#include "smawave/rod/run.hpp"

#if __has_include("smawave/point/driver.hpp")
#include "smawave/point/driver.hpp"
#define SMAWAVE_HAVE_POINT_DRIVER 1
#endif

namespace smawave::io {

RodResult run_scene(const LoadedCase& lc, const OutputStage& stage, std::vector<std::string>& notes) {
  const Scene& s = lc.scene;
  if (s.loading.history.empty())
    throw InputError(s.source, "loading.times_ms", "", "missing required key (a rod scene needs a [loading] history)");
  check_budget(s, RunKind::rod);
  const auto t0 = std::chrono::steady_clock::now();
  // output.fields = "hdf5": the solver streams every snapshot into fields.h5 as it runs.
  std::unique_ptr<Hdf5FieldWriter> fields;
  if (s.output.fields == "hdf5")
    fields = std::make_unique<Hdf5FieldWriter>(stage.file("fields.h5"), stage.file("fields.xmf"), lc.resolved_toml);
  RodResult r = run_rod(s, fields.get());
  if (fields) r.stats["field_snapshots"] = static_cast<double>(fields->snapshots());
  const double cpu = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!r.stats.count("wall_s")) r.stats["wall_s"] = cpu;
  if (r.solver != "reference" && r.waves.empty() && !r.xt.t.empty()) r.waves = measure_waves(r.xt, s);
  if (r.solver != "reference") flag_unresolved(r.waves, s);
  if (!r.reflection.present && !r.xt.t.empty()) r.reflection = measure_reflection(r.xt, r.waves, s);
  write_profiles_csv(stage.file("profiles.csv"), r);
  write_gauges_csv(stage.file("gauges.csv"), r);
  write_xt_csv(stage.file("xt.csv"), r);
  write_summary_json(stage.file("summary.json"), r, s);
  write_stats_csv(stage.file("stats.csv"), r.stats);
  if (!r.sundials_stats_csv.empty()) {
    auto out = open_out(stage.file("sundials_stats.csv"));
    out << r.sundials_stats_csv;
  }
  for (const auto& n : r.notes) notes.push_back(n);
  if (s.output.plots) {
    std::string note;
    run_plot_script("plot_run.py", {stage.dir().string(), (s.title.empty() ? s.name : s.title) + " (" + r.solver + ")"},
                    note);  // recorded in figure_log()
  }
  return r;
}

std::string run_point(const LoadedCase& lc, const OutputStage& stage, std::vector<std::string>& /*notes*/) {
#ifdef SMAWAVE_HAVE_POINT_DRIVER
  const Scene& s = lc.scene;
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
  const auto rows = drive_point(model, *integ, path, s.rod.density);
  auto out = open_out(stage.file("point.csv"));
  out << "time_ms,strain,stress_MPa,eps_tr,eps_p,n,R_MPa,stage,speed_m_per_s\n";
  for (const auto& r : rows)
    out << fmt::format("{:.8g},{:.8g},{:.8g},{:.8g},{:.8g},{:.6g},{:.6g},{},{:.6g}\n",
                       units::s_to_ms(finite(r.t, "point time")), clean(finite(r.strain, "point strain"), kTinyStrain),
                       clean(units::Pa_to_MPa(finite(r.stress, "point stress")), kTinyMPa),
                       clean(finite(r.eps_tr, "point eps_tr"), kTinyStrain), clean(finite(r.eps_p, "point eps_p"), kTinyStrain),
                       clean(finite(r.n, "point n"), kTinyStrain), clean(units::Pa_to_MPa(finite(r.R, "point R")), kTinyMPa),
                       stage_name(r.stage), finite(r.speed, "point speed"));
  out.close();
  const auto& st = integ->stats();
  write_json_file(stage.file("point_stats.json"),
                  nlohmann::json{{"integrator", std::string(integ->name())},
                                 {"calls", st.calls},
                                 {"elastic_skips", st.elastic_skips},
                                 {"steps", st.steps},
                                 {"rhs_evals", st.rhs_evals},
                                 {"jac_evals", st.jac_evals},
                                 {"nonlin_iters", st.nonlin_iters},
                                 {"error_test_fails", st.error_test_fails},
                                 {"conv_fails", st.conv_fails},
                                 {"not_converged", st.not_converged}});
  if (s.output.plots) {
    std::string note;
    run_plot_script("plot_point.py", {stage.dir().string(), s.title.empty() ? s.name : s.title}, note);  // recorded in figure_log()
  }
  return std::string(integ->name()) + " statistics:\n" +
         stats_table({{"calls", st.calls}, {"elastic_skips", st.elastic_skips}, {"steps", st.steps},
                      {"rhs_evals", st.rhs_evals}, {"jac_evals", st.jac_evals}, {"nonlin_iters", st.nonlin_iters},
                      {"error_test_fails", st.error_test_fails}, {"conv_fails", st.conv_fails},
                      {"not_converged", st.not_converged}});
#else
  (void)lc;
  (void)stage;
  throw NotImplemented("smawave point is not available yet: the point driver of issue [model] is not built");
#endif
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
