#pragma once
// Outputs. Everything a command writes goes first into a staging directory beside --out and is
// moved into --out only when the command succeeds, so a failure leaves nothing half-written.
#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "smawave/analysis/measure.hpp"
#include "smawave/core/result.hpp"
#include "smawave/io/case.hpp"

namespace smawave::io {

// --out rules (checked in the constructor, before any solve): "" and an existing regular file
// are refused; a folder holding an earlier smawave output (manifest.json) is replaced as a whole
// at commit(); any other non-empty folder is refused unless force (then files are added to it).
// Parent folders the stage created are removed again when the command fails.
class OutputStage {
 public:
  explicit OutputStage(std::filesystem::path final_dir, bool force = false);
  ~OutputStage();  // removes the staging directory unless commit() ran
  OutputStage(const OutputStage&) = delete;
  OutputStage& operator=(const OutputStage&) = delete;
  const std::filesystem::path& dir() const noexcept { return staging_; }
  std::filesystem::path file(const std::string& name) const { return staging_ / name; }
  const std::filesystem::path& final_dir() const noexcept { return final_; }
  // Move every staged file into the final directory (created if needed).
  void commit();

 private:
  void remove_created_parents() noexcept;
  std::filesystem::path final_, staging_;
  std::vector<std::filesystem::path> created_;  // parents made here, deepest first
  bool replace_ = false;
  bool committed_ = false;
};

struct RunInfo {
  std::string command;                    // e.g. "run"
  std::vector<std::string> argv;          // the full command line
  std::chrono::system_clock::time_point start;
  double wall_s = 0.0;
};

// The one finite check of every number smawave writes (CSV and JSON): a NaN or an infinity is a
// solver failure (SolverError, exit 3) and, since outputs are staged, nothing is written.
double finite(double v, std::string_view what);
// A file of the staged output, opened for writing (InputError naming it when it cannot be).
std::ofstream open_out(const std::filesystem::path& file);
// Values below these magnitudes are written as 0 (round-off, not results: 4.9e-262 MPa ahead of a
// front, -0.0 in a table); docs/outputs.md.
inline constexpr double kTinyMPa = 1e-9, kTinyVelocity = 1e-12, kTinyStrain = 1e-15;
double clean(double v, double tiny);
// A JSON file, after every number in it passed finite().
void write_json_file(const std::filesystem::path& file, const nlohmann::json& j);

std::string version_string();             // "0.1.0 (git abcdef1)"
void write_manifest(const std::filesystem::path& file, const LoadedCase& lc, const RunInfo& info,
                    const std::string& extra_json = "{}");
void write_profiles_csv(const std::filesystem::path& file, const RodResult& r);
void write_gauges_csv(const std::filesystem::path& file, const RodResult& r);
void write_xt_csv(const std::filesystem::path& file, const RodResult& r);
// summary.json's content: scene, solver, method, waves and reflection (the measurements m of r),
// energy, stats, notes, reference.
nlohmann::json summary_json(const RodResult& r, const analysis::Measurements& m, const Scene& s);
void write_summary_json(const std::filesystem::path& file, const RodResult& r, const analysis::Measurements& m,
                        const Scene& s);
// Every figure a command tried to draw, for manifest.json and --strict-plots (all threads).
struct FigureRecord {
  std::string script, folder;
  bool ok = false;
  std::string message;  // why it failed
};
std::vector<FigureRecord> figure_log();
void clear_figure_log();
// Run scripts/<script> with python3 (no shell: posix_spawn with an argv array) on the staged files; returns false (and a note) if
// matplotlib is missing or the script fails; plots are never required for a run to succeed.
bool run_plot_script(const std::string& script, const std::vector<std::string>& args, std::string& note);
// The directory holding cases/, scripts/, validation/: SMAWAVE_HOME if set, else an installed
// PREFIX/share/smawave above the running program (or Python module), else the source tree.
std::filesystem::path source_dir();

}  // namespace smawave::io
