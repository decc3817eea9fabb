#pragma once
// The work behind each subcommand, callable from tests and from the validation suite: the typed
// workflow (io/workflows.hpp) and then the files. The CLI only parses arguments, calls these, and
// reports.
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "smawave/core/result.hpp"
#include "smawave/io/case.hpp"
#include "smawave/io/output.hpp"

namespace smawave::io {

// Run the scene's rod solver, measure the wave table (MPM, MOL) and write every output of a
// run into the stage: profiles.csv, gauges.csv, xt.csv, summary.json, plots. Returns the result.
RodResult run_scene(const LoadedCase& lc, const OutputStage& stage, std::vector<std::string>& notes);

// Every file of a run (the CSVs, summary.json, stats.csv, sundials_stats.csv), no plots.
void write_run(const LoadedCase& lc, const RodResult& r, const OutputStage& stage);

// Drive one material point through the scene's [point] path; writes point.csv and plots.
// Returns the integrator's statistics as a table for the terminal.
std::string run_point(const LoadedCase& lc, const OutputStage& stage, std::vector<std::string>& notes);

// The solver's statistics for the terminal: SUNDIALS' own table (MOL) and smawave's counters,
// each "name = value" as SUNDIALS prints them.
std::string run_statistics_text(const RodResult& r);
std::string stats_table(const std::map<std::string, double>& stats);
// stats.csv: name,value for every counter and timing of the run.
void write_stats_csv(const std::filesystem::path& file, const std::map<std::string, double>& stats);

// One line per wave for the terminal.
std::string wave_table_text(const RodResult& r);

}  // namespace smawave::io
