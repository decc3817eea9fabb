#include "smawave/io/output.hpp"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <random>
#include <sstream>
#include <cerrno>
#include <csignal>
#include <dlfcn.h>
#include <unistd.h>
#include <mutex>

#include <CLI/Version.hpp>
#include <Eigen/Core>
#include <boost/version.hpp>
#include <fftw3.h>
#include <fmt/format.h>
#include <gsl/gsl_version.h>
#include <nlohmann/json.hpp>
#include <sundials/sundials_config.h>
#include <toml++/toml.h>

#include "smawave/core/error.hpp"
#include "smawave/core/units.hpp"
#include "smawave/io/process.hpp"
#include "smawave/reference/reference.hpp"

#include "smawave_git_commit.hpp"  // generated at build time (cmake/GitCommit.cmake)

namespace smawave::io {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// A run killed by a signal cannot remove its staging directory. The next stage for the same
// --out removes those whose process (the pid in the name) no longer exists.
void remove_stale_stages(const fs::path& parent, const std::string& name) {
  const std::string prefix = "." + name + ".staging-";
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(parent, ec)) {
    const std::string f = entry.path().filename().string();
    if (f.rfind(prefix, 0) != 0 || !entry.is_directory(ec)) continue;
    const std::string rest = f.substr(prefix.size());
    char* end = nullptr;
    const long pid = std::strtol(rest.c_str(), &end, 10);
    if (end == rest.c_str() || *end != '-' || pid <= 0) continue;
    if (::kill(static_cast<pid_t>(pid), 0) == -1 && errno == ESRCH) fs::remove_all(entry.path(), ec);
  }
}

}  // namespace

OutputStage::OutputStage(fs::path final_dir, bool force) : final_(std::move(final_dir)) {
  const std::string shown = final_.string();
  if (shown.empty()) throw InputError("", "--out", "\"\"", "must name a folder");
  std::error_code ec;
  const fs::file_status st = fs::status(final_, ec);
  if (fs::exists(st) && !fs::is_directory(st))
    throw InputError("", "--out", shown, "is an existing file, not a folder");
  if (fs::is_directory(st)) {
    if (fs::exists(final_ / "manifest.json")) {
      replace_ = true;  // an earlier smawave output: replaced as a whole at commit()
    } else if (!fs::is_empty(final_, ec)) {
      if (!force)
        throw InputError("", "--out", shown,
                         "is a non-empty folder that smawave did not write (no manifest.json); "
                         "choose another folder or pass --force to write into it");
    }
  }
  const fs::path parent = final_.has_parent_path() ? final_.parent_path() : fs::path(".");
  // The parents this stage creates are removed again if the command fails.
  for (fs::path p = parent; !p.empty() && !fs::exists(p, ec); p = p.parent_path()) {
    created_.push_back(p);
    if (!p.has_parent_path() || p.parent_path() == p) break;
  }
  fs::create_directories(parent, ec);
  if (ec) {
    remove_created_parents();
    throw InputError("", "--out", shown, "cannot create the parent folder: " + ec.message());
  }
  remove_stale_stages(parent, final_.filename().string());
  std::random_device rd;
  staging_ = parent / fmt::format(".{}.staging-{}-{:x}", final_.filename().string(), ::getpid(), rd());
  fs::create_directories(staging_, ec);
  if (ec) {
    remove_created_parents();
    throw InputError("", "--out", shown, "cannot create a folder there: " + ec.message());
  }
}

void OutputStage::remove_created_parents() noexcept {
  std::error_code ec;
  for (const auto& p : created_)  // deepest first; only folders left empty
    if (fs::is_empty(p, ec) && !ec) fs::remove(p, ec);
}

OutputStage::~OutputStage() {
  if (committed_) return;
  std::error_code ec;
  fs::remove_all(staging_, ec);
  remove_created_parents();
}

void OutputStage::commit() {
  std::error_code ec;
  const std::string shown = final_.string();
  auto fail = [&](const std::string& what) {
    throw InputError("", "--out", shown, what + ": " + ec.message());
  };
  if (!fs::exists(final_, ec)) {
    fs::rename(staging_, final_, ec);  // one atomic move
    if (ec) fail("cannot move the output there");
    committed_ = true;
    return;
  }
  if (replace_) {
    // An earlier smawave output: swap the new folder in, then remove the old one, so old and
    // new files never mix.
    const fs::path old = final_.parent_path() / fmt::format(".{}.old-{}", final_.filename().string(), ::getpid());
    fs::remove_all(old, ec);
    fs::rename(final_, old, ec);
    if (ec) fail("cannot move the earlier output aside");
    fs::rename(staging_, final_, ec);
    if (ec) {
      std::error_code ec2;
      fs::rename(old, final_, ec2);
      fail("cannot move the output there");
    }
    fs::remove_all(old, ec);
    committed_ = true;
    return;
  }
  // An empty folder, or --force into a folder smawave did not write: add our files to it.
  for (const auto& entry : fs::directory_iterator(staging_)) {
    const fs::path target = final_ / entry.path().filename();
    if (fs::is_directory(target) || fs::is_directory(entry.path())) fs::remove_all(target, ec);
    fs::rename(entry.path(), target, ec);
    if (ec) fail("cannot move " + target.string() + " there");
  }
  fs::remove_all(staging_, ec);
  committed_ = true;
}

std::ofstream open_out(const fs::path& file) {
  std::ofstream out(file);
  if (!out) throw InputError("", "--out", file.string(), "cannot write the file");
  return out;  // every number is written by fmt, std::to_chars or the JSON library, never by operator<<
}

double clean(double v, double tiny) {
  return std::abs(v) < tiny ? 0.0 : v;  // also turns -0.0 into 0
}

double finite(double v, std::string_view what) {
  if (!std::isfinite(v))
    throw SolverError("output", "finite", 0, "NON_FINITE", 0.0,
                      fmt::format("{} is {}: a solver produced a non-finite number; nothing was written", what,
                                  std::isnan(v) ? "NaN" : "infinite"));
  return v;
}

std::string version_string() {
  return fmt::format("{} (git {})", SMAWAVE_VERSION, SMAWAVE_GIT_COMMIT);
}

fs::path source_dir() {
  if (const char* home = std::getenv("SMAWAVE_HOME")) return home;
  // An installed smawave (cmake --install) keeps its data in PREFIX/share/smawave: look for it
  // above the file this code was loaded from (PREFIX/bin/smawave, or the Python module in
  // PREFIX/lib/python3.X/dist-packages/smawave), so that a moved prefix still works.
  static const fs::path installed = [] {
    Dl_info info{};
    if (::dladdr(reinterpret_cast<void*>(&source_dir), &info) == 0 || !info.dli_fname) return fs::path();
    std::error_code ec;
    const fs::path self = fs::canonical(info.dli_fname, ec);
    if (ec) return fs::path();
    fs::path dir = self.parent_path();
    for (int up = 0; up < 5 && dir.has_parent_path() && dir != dir.parent_path(); ++up, dir = dir.parent_path())
      if (fs::is_regular_file(dir / "share" / "smawave" / "scripts" / "plot_run.py", ec))
        return dir / "share" / "smawave";
    return fs::path();
  }();
  if (!installed.empty()) return installed;
  return SMAWAVE_SOURCE_DIR;
}

namespace {

std::string iso_time(std::chrono::system_clock::time_point tp) {
  const std::time_t t = std::chrono::system_clock::to_time_t(tp);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}


// A statistic whose name carries no unit and whose value is a whole number is a counter, written
// as a JSON integer ("cells": 1000, not 1000.0).
bool is_counter(const std::string& name, double v) {
  static const char* units[] = {"_s", "_m", "_ms", "_MPa", "_J_per_m2", "_per_s", "_error", "_GiB"};
  for (const char* u : units) {
    const std::size_t n = std::strlen(u);
    if (name.size() > n && name.compare(name.size() - n, n, u) == 0) return false;
  }
  return v == std::floor(v) && std::abs(v) < 9e15;
}

void check_json(const json& j, const std::string& path) {
  if (j.is_number_float()) {
    finite(j.get<double>(), path);
  } else if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it) check_json(it.value(), path + "." + it.key());
  } else if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i) check_json(j[i], fmt::format("{}[{}]", path, i));
  }
}

}  // namespace

void write_json_file(const fs::path& file, const json& j) {
  check_json(j, file.filename().string());
  auto out = open_out(file);
  out << j.dump(2) << '\n';
}

void write_manifest(const fs::path& file, const LoadedCase& lc, const RunInfo& info, const std::string& extra_json) {
  json m;
  m["program"] = "smawave";
  m["version"] = SMAWAVE_VERSION;
  m["git_commit"] = SMAWAVE_GIT_COMMIT;
  m["command"] = info.command;
  m["argv"] = info.argv;
  m["case_file"] = lc.scene.source;
  m["data_dir"] = source_dir().string();  // where the plot scripts and default suite came from
  m["scene"] = json::parse(lc.resolved_json);
  m["scene_toml"] = lc.resolved_toml;
  m["start_time_utc"] = iso_time(info.start);
  m["wall_time_s"] = info.wall_s;
  m["dependencies"] = {
      {"sundials", SUNDIALS_VERSION},
      {"eigen", fmt::format("{}.{}.{}", EIGEN_WORLD_VERSION, EIGEN_MAJOR_VERSION, EIGEN_MINOR_VERSION)},
      {"gsl", GSL_VERSION},
      {"fftw", std::string(fftw_version)},
      {"boost", BOOST_LIB_VERSION},
      {"tomlplusplus", fmt::format("{}.{}.{}", TOML_LIB_MAJOR, TOML_LIB_MINOR, TOML_LIB_PATCH)},
      {"cli11", CLI11_VERSION},
      {"fmt", fmt::format("{}.{}.{}", FMT_VERSION / 10000, FMT_VERSION / 100 % 100, FMT_VERSION % 100)},
      {"nlohmann_json", fmt::format("{}.{}.{}", NLOHMANN_JSON_VERSION_MAJOR, NLOHMANN_JSON_VERSION_MINOR,
                                    NLOHMANN_JSON_VERSION_PATCH)},
      {"compiler", fmt::format("g++ {}.{}.{}", __GNUC__, __GNUC_MINOR__, __GNUC_PATCHLEVEL__)}};
  m["extra"] = json::parse(extra_json);
  json figs = json::array();
  const std::string here = file.parent_path().string();
  for (const auto& f : figure_log())  // the figures drawn in this folder and below it
    if (f.folder.rfind(here, 0) == 0)
      figs.push_back({{"script", f.script}, {"ok", f.ok}, {"message", f.message}});
  m["figures"] = figs;
  write_json_file(file, m);
}

namespace {

// The lines of a large CSV file in a buffer, each number as printf's %.<digits>g (the characters
// fmt's {:.<digits>g} writes) by std::to_chars: a formatted string per line cost a third of a
// 500-cell Fig. 10 run's instructions in its 120 000-line x-t field (docs/perf/mpm.md).
class CsvLines {
 public:
  explicit CsvLines(std::ofstream& out) : out_(out) { buf_.reserve(kFlush + 256); }
  // A number and its separator (',' or '\n').
  CsvLines& put(double v, int digits, char sep = ',') {
    char t[48];
    const auto res = std::to_chars(t, t + sizeof t, v, std::chars_format::general, digits);
    buf_.append(t, res.ptr);
    buf_ += sep;
    if (sep == '\n' && buf_.size() >= kFlush) flush();
    return *this;
  }
  void flush() {
    out_.write(buf_.data(), static_cast<std::streamsize>(buf_.size()));
    buf_.clear();
  }

 private:
  static constexpr std::size_t kFlush = 1 << 16;
  std::ofstream& out_;
  std::string buf_;
};

}  // namespace

void write_profiles_csv(const fs::path& file, const RodResult& r) {
  auto out = open_out(file);
  out << "time_ms,x_m,stress_MPa,velocity_m_per_s,strain\n";
  CsvLines csv(out);
  for (const auto& p : r.profiles)
    for (std::size_t i = 0; i < p.x.size(); ++i)
      csv.put(units::s_to_ms(finite(p.t, "profile time")), 6)
          .put(finite(p.x[i], "profile position"), 8)
          .put(clean(units::Pa_to_MPa(finite(p.stress[i], "profile stress")), kTinyMPa), 8)
          .put(clean(finite(p.velocity[i], "profile velocity"), kTinyVelocity), 8)
          .put(i < p.strain.size() ? clean(finite(p.strain[i], "profile strain"), kTinyStrain) : 0.0, 8, '\n');
  csv.flush();
}

void write_gauges_csv(const fs::path& file, const RodResult& r) {
  auto out = open_out(file);
  out << "time_ms,gauge_m,stress_MPa,velocity_m_per_s\n";
  CsvLines csv(out);
  for (const auto& g : r.gauges)
    for (std::size_t i = 0; i < g.t.size(); ++i)
      csv.put(units::s_to_ms(finite(g.t[i], "gauge time")), 8)
          .put(finite(g.x, "gauge position"), 6)
          .put(clean(units::Pa_to_MPa(finite(g.stress[i], "gauge stress")), kTinyMPa), 8)
          .put(i < g.velocity.size() ? clean(finite(g.velocity[i], "gauge velocity"), kTinyVelocity) : 0.0, 8, '\n');
  csv.flush();
}

void write_xt_csv(const fs::path& file, const RodResult& r) {
  auto out = open_out(file);
  out << "time_ms,x_m,stress_MPa\n";
  CsvLines csv(out);
  const auto& xt = r.xt;
  for (std::size_t it = 0; it < xt.t.size(); ++it)
    for (std::size_t ix = 0; ix < xt.x.size(); ++ix)
      csv.put(units::s_to_ms(finite(xt.t[it], "x-t time")), 6)
          .put(finite(xt.x[ix], "x-t position"), 6)
          .put(clean(units::Pa_to_MPa(finite(xt.at(it, ix), "x-t stress")), kTinyMPa), 6, '\n');
  csv.flush();
}

json summary_json(const RodResult& r, const analysis::Measurements& m, const Scene& s) {
  json j;
  j["scene"] = s.name;
  j["solver"] = r.solver;
  j["method"] = r.method;
  json waves = json::array();
  for (const auto& w : m.waves) {
    json o{{"kind", w.kind},
           {"speed_m_per_s", finite(w.speed, "wave speed")},
           {"speed_stderr_m_per_s", w.speed_stderr},
           {"speed_leading_m_per_s", w.speed_leading},
           {"speed_trailing_m_per_s", w.speed_trailing},
           {"stress_ahead_MPa", clean(units::Pa_to_MPa(w.stress_ahead), kTinyMPa)},
           {"stress_behind_MPa", clean(units::Pa_to_MPa(w.stress_behind), kTinyMPa)},
           {"born_ms", units::s_to_ms(w.born_t)},
           {"born_m", w.born_x},
           {"samples", w.samples},
           {"resolved", w.resolved}};
    if (!w.resolved) o["unresolved_reason"] = w.unresolved_reason;
    o["died_ms"] = w.died_t ? json(units::s_to_ms(*w.died_t)) : json(nullptr);
    o["died_m"] = w.died_x ? json(*w.died_x) : json(nullptr);
    waves.push_back(o);
  }
  j["waves"] = waves;
  const Reflection& rf = m.reflection;
  if (rf.present)
    j["reflection"] = {{"incident_MPa", units::Pa_to_MPa(rf.incident)},
                       {"reflected_increment_MPa", units::Pa_to_MPa(rf.reflected_increment)},
                       {"eq72b_MPa", units::Pa_to_MPa(rf.eq72b)},
                       {"eq74_MPa", units::Pa_to_MPa(rf.eq74)},
                       {"time_ms", units::s_to_ms(rf.t)}};
  else
    j["reflection"] = nullptr;
  json energy = json::array();
  for (const auto& e : r.energy)
    energy.push_back({{"time_ms", units::s_to_ms(e.t)},
                      {"external_work_J_per_m2", e.external_work},
                      {"kinetic_J_per_m2", e.kinetic},
                      {"stored_J_per_m2", e.stored},
                      {"dissipated_J_per_m2", e.dissipated},
                      {"balance_error", e.balance_error}});
  j["energy"] = energy;
  json stats = json::object();
  for (const auto& [k, v] : r.stats) stats[k] = is_counter(k, v) ? json(static_cast<std::int64_t>(v)) : json(v);
  j["stats"] = stats;
  j["notes"] = r.notes;
  const ReferenceValidity rv = reference_validity(s);
  j["reference"] = {{"exact", rv.exact}, {"note", rv.why}};
  return j;
}

void write_summary_json(const fs::path& file, const RodResult& r, const analysis::Measurements& m, const Scene& s) {
  write_json_file(file, summary_json(r, m, s));
}

namespace {
std::mutex g_fig_mutex;
std::vector<FigureRecord> g_figures;
}  // namespace

std::vector<FigureRecord> figure_log() {
  std::lock_guard<std::mutex> lock(g_fig_mutex);
  return g_figures;
}

void clear_figure_log() {
  std::lock_guard<std::mutex> lock(g_fig_mutex);
  g_figures.clear();
}

bool run_plot_script(const std::string& script, const std::vector<std::string>& args, std::string& note) {
  auto record = [&](bool ok, const std::string& message) {
    std::lock_guard<std::mutex> lock(g_fig_mutex);
    g_figures.push_back({script, args.empty() ? std::string{} : args.front(), ok, message});
    return ok;
  };
  const fs::path path = source_dir() / "scripts" / script;
  if (!fs::exists(path)) {
    note = "plot script not found: " + path.string();
    return record(false, note);
  }
  // Debian's python3 carries python3-matplotlib; a python3 earlier in PATH (pyenv, venv) may not.
  std::string python = "python3";
  if (const char* env = std::getenv("SMAWAVE_PYTHON")) python = env;
  else if (fs::exists("/usr/bin/python3")) python = "/usr/bin/python3";
  // No shell: the script path, the output folder and the title are argv words, never parsed.
  std::vector<std::string> argv{python, path.string()};
  argv.insert(argv.end(), args.begin(), args.end());
  const ProcessResult pr = run_process(argv, 600.0);
  if (pr.ok()) return record(true, "");
  std::string why = !pr.started ? pr.output
                    : pr.timed_out ? "timed out after 600 s"
                    : pr.signal ? fmt::format("killed by signal {}", pr.signal)
                                : fmt::format("exit {}", pr.exit_code);
  std::string tail = pr.started ? pr.output : std::string{};
  if (tail.size() > 300) tail = "..." + tail.substr(tail.size() - 300);
  for (auto& c : tail)
    if (c == '\n') c = ' ';
  note = "plotting failed (" + script + "): " + why + (tail.empty() ? "" : ": " + tail);
  return record(false, note);
}

}  // namespace smawave::io
