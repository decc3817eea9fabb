#pragma once
// Outputs. Everything a command writes goes first into a staging directory beside --out and is
// moved into --out only when the command succeeds, so a failure leaves nothing half-written.
#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

#include "smawave/core/result.hpp"
#include "smawave/io/case.hpp"

namespace smawave::io {

class OutputStage {
 public:
  explicit OutputStage(std::filesystem::path final_dir);
  ~OutputStage();  // removes the staging directory unless commit() ran
  OutputStage(const OutputStage&) = delete;
  OutputStage& operator=(const OutputStage&) = delete;
  const std::filesystem::path& dir() const noexcept { return staging_; }
  std::filesystem::path file(const std::string& name) const { return staging_ / name; }
  const std::filesystem::path& final_dir() const noexcept { return final_; }
  // Move every staged file into the final directory (created if needed).
  void commit();

 private:
  std::filesystem::path final_, staging_;
  bool committed_ = false;
};

struct RunInfo {
  std::string command;                    // e.g. "run"
  std::vector<std::string> argv;          // the full command line
  std::chrono::system_clock::time_point start;
  double wall_s = 0.0;
};

std::string version_string();             // "0.1.0 (git abcdef1)"
void write_manifest(const std::filesystem::path& file, const LoadedCase& lc, const RunInfo& info,
                    const std::string& extra_json = "{}");
void write_profiles_csv(const std::filesystem::path& file, const RodResult& r);
void write_gauges_csv(const std::filesystem::path& file, const RodResult& r);
void write_xt_csv(const std::filesystem::path& file, const RodResult& r);
void write_summary_json(const std::filesystem::path& file, const RodResult& r, const Scene& s);
// Run scripts/<script> with python3 on the staged files; returns false (and a note) if
// matplotlib is missing or the script fails; plots are never required for a run to succeed.
bool run_plot_script(const std::string& script, const std::vector<std::string>& args, std::string& note);
// The directory holding cases/, scripts/, validation/ (compile-time source dir, or SMAWAVE_HOME).
std::filesystem::path source_dir();

}  // namespace smawave::io
