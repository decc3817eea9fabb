// The validation suite's report writers: errors.csv, report.md, report.tex and suite.json, from
// the error table and the jobs (they format, never measure).
#include <algorithm>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "smawave/core/text.hpp"
#include "smawave/core/units.hpp"
#include "internal.hpp"

namespace smawave::workflows {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {


std::string num(const std::optional<double>& v, const char* f = "{:.6g}") {
  // + 0.0 turns -0.0 into 0 (docs/outputs.md)
  return v ? fmt::format(fmt::runtime(f), io::finite(*v, "validation table value") + 0.0) : std::string();
}

std::string pass_text(const std::optional<bool>& p) { return p ? (*p ? "yes" : "no") : ""; }

std::string pct_text(const std::optional<double>& v) { return v ? fmt::format("{:+.2f}%", 100 * *v) : ""; }

}  // namespace

void write_errors_csv(const fs::path& file, const std::vector<ErrorRow>& rows) {
  auto out = io::open_out(file);
  out << "scene,quantity,unit,reference,mpm,mpm_rel_error,mol,mol_rel_error,paper,bekker,band,pass,"
         "mpm_mol_rel_error,reference_rel_error,rel_to,note\n";
  for (const auto& r : rows)
    out << fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", csv_field(r.scene), csv_field(r.quantity),
                       csv_field(r.unit), num(r.reference), num(r.mpm), num(r.mpm_rel, "{:.4g}"), num(r.mol),
                       num(r.mol_rel, "{:.4g}"), num(r.paper), num(r.bekker), csv_field(r.band), pass_text(r.pass),
                       num(r.mpm_mol_rel, "{:.4g}"), num(r.reference_rel, "{:.4g}"), r.rel_to, csv_field(r.note));
}

void write_report_md(const fs::path& file, const Suite& suite, const ValidationReport& rep, bool full) {
  auto out = io::open_out(file);
  out << "# " << suite.title << "\n\n";
  out << fmt::format("smawave {} · suite `{}` · {} resolution · `{}` · {:.1f} s\n\n", io::version_string(), suite.path,
                     full ? "full" : "default", rep.command_line, rep.wall_s);
  int ok = 0;
  for (const auto& j : rep.jobs) ok += j.status == "ok";
  out << fmt::format("{} jobs, {} ran, {} did not. Bands: {} checked, {} failed.\n\n", rep.jobs.size(), ok,
                     rep.jobs.size() - static_cast<std::size_t>(ok), rep.bands_checked, rep.bands_failed);
  out << "## The reference per scene\n\n| scene | reference |\n|---|---|\n";
  std::vector<std::string> listed;
  for (const auto& j : rep.jobs)
    if (std::find(listed.begin(), listed.end(), j.scene) == listed.end()) {
      listed.push_back(j.scene);
      out << fmt::format("| {} | {} |\n", j.scene, j.reference);
    }
  out << "\n";
  out << "## Jobs\n\n| scene | solver | status | method | wall s | message |\n|---|---|---|---|---:|---|\n";
  for (const auto& j : rep.jobs)
    out << fmt::format("| {} | {} | {} | {} | {:.2f} | {} |\n", j.scene, j.solver, j.status, j.result.method, j.wall_s,
                       j.message);
  out << "\n## Errors\n\nRelative errors are against the reference (rows `(xcorr vs fronts)`: each solver's "
         "cross-correlation speed against its own front-tracking speed; the reference's against its exact speed).\n\n";
  out << "| scene | quantity | unit | reference | mpm | mpm err | mol | mol err | mpm-mol | paper | Bekker | band | pass | note |\n"
         "|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---|---|---|\n";
  for (const auto& r : rep.rows) {
    const auto ref = r.rel_to == "fronts" && r.reference ? num(r.reference, "{:.5g}") + " (" + pct_text(r.reference_rel) + ")"
                                                         : num(r.reference, "{:.5g}");
    out << fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n", r.scene, r.quantity,
                       r.unit, ref, num(r.mpm, "{:.5g}"), pct_text(r.mpm_rel), num(r.mol, "{:.5g}"), pct_text(r.mol_rel),
                       pct_text(r.mpm_mol_rel), num(r.paper, "{:.4g}"), num(r.bekker, "{:.4g}"), r.band,
                       r.pass ? (*r.pass ? "yes" : "**no**") : "", r.note);
  }
  std::vector<const ErrorRow*> failed;
  for (const auto& r : rep.rows)
    if (r.pass && !*r.pass) failed.push_back(&r);
  out << "\n## Failed bands\n\n";
  if (failed.empty()) out << "None.\n";
  for (const auto* r : failed) out << fmt::format("- {} {}: {} ({})\n", r->scene, r->quantity, r->band, r->note);
  out << "\n## Figures\n\n";
  for (const auto& f : suite.figures) out << fmt::format("- [{}]({}.png): {}\n", f.name, f.name, f.title);
  for (const auto& s : suite.scenes) out << fmt::format("- [{} x-t]({}_xt.png)\n", s.name, s.name);
  if (!rep.notes.empty()) {
    out << "\n## Notes\n\n";
    for (const auto& n : rep.notes) out << "- " << n << "\n";
  }
}

namespace {

std::string tex(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '_': out += "\\_"; break;
      case '%': out += "\\%"; break;
      case '&': out += "\\&"; break;
      case '#': out += "\\#"; break;
      case '$': out += "\\$"; break;
      case '^': out += "\\^{}"; break;
      case '~': out += "\\textasciitilde{}"; break;
      case '{': out += "\\{"; break;
      case '}': out += "\\}"; break;
      case '\\': out += "\\textbackslash{}"; break;
      default: out += c;
    }
  }
  return out;
}

}  // namespace

void write_report_tex(const fs::path& file, const std::vector<ErrorRow>& rows) {
  auto out = io::open_out(file);
  out << "% smawave validation: the error table (errors.csv). Needs \\usepackage{booktabs,longtable}.\n"
         "% Compile standalone with pdflatex report.tex, or \\input the longtable into a document.\n"
         "\\documentclass{article}\n\\usepackage[margin=1.5cm,landscape]{geometry}\n\\usepackage{booktabs,longtable}\n"
         "\\begin{document}\n\\small\n"
         "\\begin{longtable}{llrrrrrrrrl}\n\\toprule\n"
         "scene & quantity & unit & reference & MPM & err. & MOL & err. & paper & Bekker & pass\\\\\n\\midrule\n"
         "\\endhead\n";
  for (const auto& r : rows)
    out << fmt::format("{} & {} & {} & {} & {} & {} & {} & {} & {} & {} & {}\\\\\n", tex(r.scene), tex(r.quantity),
                       tex(r.unit), num(r.reference, "{:.5g}"), num(r.mpm, "{:.5g}"), tex(pct_text(r.mpm_rel)),
                       num(r.mol, "{:.5g}"), tex(pct_text(r.mol_rel)), num(r.paper, "{:.4g}"), num(r.bekker, "{:.4g}"),
                       pass_text(r.pass));
  out << "\\bottomrule\n\\end{longtable}\n\\end{document}\n";
}

namespace detail {

void write_suite_json(const fs::path& file, const Suite& suite, const std::vector<Job>& jobs,
                      const std::vector<JobResult>& res, bool full) {
  json j;
  j["title"] = suite.title;
  j["suite"] = suite.path;
  j["full"] = full;
  json figs = json::array();
  for (const auto& f : suite.figures)
    figs.push_back({{"name", f.name}, {"title", f.title}, {"scenes", f.scenes}, {"times_ms", f.times_ms}});
  j["figures"] = figs;
  json scenes = json::array();
  for (const auto& sc : suite.scenes) {
    json s{{"name", sc.name}, {"figure", sc.figure}, {"case", sc.case_file}, {"exact", sc.exact}};
    json solvers = json::array();
    std::string title;
    for (std::size_t i = 0; i < jobs.size(); ++i) {
      if (jobs[i].scene != &sc) continue;
      std::vector<double> times;
      for (double t : jobs[i].lc.scene.output.profile_times) times.push_back(units::s_to_ms(t));
      s["profile_times_ms"] = times;
      s["gauges_m"] = jobs[i].lc.scene.output.gauges;
      solvers.push_back({{"solver", res[i].solver},
                         {"status", res[i].status},
                         {"message", res[i].message},
                         {"method", res[i].result.method},
                         {"wall_s", res[i].wall_s},
                         {"dir", sc.name + "/" + res[i].solver}});
    }
    s["solvers"] = solvers;
    scenes.push_back(s);
  }
  j["scenes"] = scenes;
  io::write_json_file(file, j);
}

}  // namespace detail

}  // namespace smawave::workflows
