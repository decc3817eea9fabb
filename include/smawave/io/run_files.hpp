#pragma once
// The files and terminal text of one run (`smawave run`, `smawave point`, each validation job):
// written from what the solver returned and what analysis::measure measured; nothing here
// solves or measures.
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "smawave/analysis/measure.hpp"
#include "smawave/core/result.hpp"
#include "smawave/io/case.hpp"
#include "smawave/io/output.hpp"
#include "smawave/point/driver.hpp"

namespace smawave::io {

// Every file of a rod run (profiles.csv, gauges.csv, xt.csv, summary.json, stats.csv,
// sundials_stats.csv), no plots.
void write_run(const LoadedCase& lc, const RodResult& r, const analysis::Measurements& m, const OutputStage& stage);

// point.csv (ms, MPa) and point_stats.json of a point path.
void write_point_csv(const std::filesystem::path& file, const std::vector<PointRow>& rows);
void write_point_stats_json(const std::filesystem::path& file, const std::string& integrator, const PointStats& st);
// The counters point_stats.json and the terminal show, by name.
std::map<std::string, double> point_stats_map(const PointStats& st);

// The solver's statistics for the terminal: SUNDIALS' own table (MOL) and smawave's counters,
// each "name = value" as SUNDIALS prints them.
std::string run_statistics_text(const RodResult& r);
std::string stats_table(const std::map<std::string, double>& stats);
// stats.csv: name,value for every counter and timing of the run.
void write_stats_csv(const std::filesystem::path& file, const std::map<std::string, double>& stats);

// One line per measured wave for the terminal, then the reflection.
std::string wave_table_text(const analysis::Measurements& m);

}  // namespace smawave::io
