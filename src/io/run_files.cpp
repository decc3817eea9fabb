// The files and terminal text of one run (include/smawave/io/run_files.hpp).
#include "smawave/io/run_files.hpp"

#include <cmath>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "smawave/core/units.hpp"

namespace smawave::io {

void write_run(const LoadedCase& lc, const RodResult& r, const analysis::Measurements& m, const OutputStage& stage) {
  write_profiles_csv(stage.file("profiles.csv"), r);
  write_gauges_csv(stage.file("gauges.csv"), r);
  write_xt_csv(stage.file("xt.csv"), r);
  write_summary_json(stage.file("summary.json"), r, m, lc.scene);
  write_stats_csv(stage.file("stats.csv"), r.stats);
  if (!r.sundials_stats_csv.empty()) {
    auto out = open_out(stage.file("sundials_stats.csv"));
    out << r.sundials_stats_csv;
  }
}

void write_point_csv(const std::filesystem::path& file, const std::vector<PointRow>& rows) {
  auto out = open_out(file);
  out << "time_ms,strain,stress_MPa,eps_tr,eps_p,n,R_MPa,stage,speed_m_per_s\n";
  for (const auto& r : rows)
    out << fmt::format("{:.8g},{:.8g},{:.8g},{:.8g},{:.8g},{:.6g},{:.6g},{},{:.6g}\n",
                       units::s_to_ms(finite(r.t, "point time")), clean(finite(r.strain, "point strain"), kTinyStrain),
                       clean(units::Pa_to_MPa(finite(r.stress, "point stress")), kTinyMPa),
                       clean(finite(r.eps_tr, "point eps_tr"), kTinyStrain), clean(finite(r.eps_p, "point eps_p"), kTinyStrain),
                       clean(finite(r.n, "point n"), kTinyStrain), clean(units::Pa_to_MPa(finite(r.R, "point R")), kTinyMPa),
                       stage_name(r.stage), finite(r.speed, "point speed"));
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

void write_point_stats_json(const std::filesystem::path& file, const std::string& integrator, const PointStats& st) {
  nlohmann::json j{{"integrator", integrator}};
  for (const auto& [k, v] : point_stats_map(st)) j[k] = static_cast<long>(v);  // counters: integers
  write_json_file(file, j);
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

std::string wave_table_text(const analysis::Measurements& m) {
  std::string out = fmt::format("{:<28} {:>10} {:>8} {:>11} {:>11} {:>9} {:>9}\n", "wave", "speed m/s", "+-",
                                "ahead MPa", "behind MPa", "born ms", "died ms");
  for (const auto& w : m.waves)
    out += fmt::format("{:<28} {:>10.1f} {:>8.1f} {:>11.1f} {:>11.1f} {:>9.4f} {:>9}\n", w.kind, w.speed,
                       w.speed_stderr, units::Pa_to_MPa(w.stress_ahead), units::Pa_to_MPa(w.stress_behind),
                       units::s_to_ms(w.born_t), w.died_t ? fmt::format("{:.4f}", units::s_to_ms(*w.died_t)) : "-") +
           (w.resolved ? "" : "  UNRESOLVED: " + w.unresolved_reason + "\n");
  const Reflection& rf = m.reflection;
  if (rf.present)
    out += fmt::format("reflection: incident {:.1f} MPa, increment {:.1f} MPa (eq. 72b: {:.1f}, eq. 74: {:.1f})\n",
                       units::Pa_to_MPa(rf.incident), units::Pa_to_MPa(rf.reflected_increment),
                       units::Pa_to_MPa(rf.eq72b), units::Pa_to_MPa(rf.eq74));
  return out;
}

}  // namespace smawave::io
