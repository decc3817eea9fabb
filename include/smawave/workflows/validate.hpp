#pragma once
// The validation suite (`smawave validate`, docs/validation.md).
//
// A suite file (validation/suite.toml) lists scenes (case files), the rod solvers that run each,
// the --set overrides of the default and the --full resolution, the tolerances of the acceptance
// bands, the paper's numbers (shown beside ours, never used to tune or to pass), the cross-scene
// ratios and the paper figures to redraw. Every (scene, solver) is one job; jobs run in parallel
// threads, each writing a normal run (profiles.csv, gauges.csv, xt.csv, summary.json,
// manifest.json) into DIR/<scene>/<solver>/. A job that fails is a result, never a crash.
//
// Every wave is measured twice, once per job by analysis::measure: by its front positions against
// time (fronts.hpp, GSL fit) and by the time shift between two gauges (xcorr.hpp, FFTW); the jobs
// of one scene are then matched to its key waves by analysis::compare. The error table reads
// those measurements and never measures. It compares MPM and MOL with the reference (where it
// is exact: acceptance bands on that difference) or with each other (viscous scenes: the
// reference follows the backbone at the nominal rate and is not exact), and the two measuring
// methods with each other.
//
// Files: validate/plan.cpp (load_suite, the job list), validate/jobs.cpp (running, measuring,
// compare_jobs), validate/table.cpp (build_rows), validate/report.cpp (the writers).
#include <cstdio>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "smawave/analysis/measure.hpp"
#include "smawave/core/result.hpp"
#include "smawave/io/case.hpp"
#include "smawave/io/output.hpp"

namespace smawave::workflows {

struct SuiteTolerances {
  double exact_speed = 0.02;        // MPM, MOL wave speed against an exact reference
  double exact_reflection = 0.03;   // MPM, MOL reflected increment against an exact reference
  double methods = 0.02;            // cross-correlation against front tracking, same solver
  double solvers_full = 0.02;       // MPM against MOL on viscous scenes, --full resolution
  double solvers_default = 0.05;    // MPM against MOL on viscous scenes, default resolution
  double min_jump_rel = 0.03;       // waves smaller than this fraction of the peak stress are not rows
};

// The paper's (and Bekker et al.'s) value of one quantity of one scene.
struct PaperValue {
  std::string quantity;             // as in the error table, e.g. "speed transformation"
  std::optional<double> paper, bekker;
  std::string eq;                   // reflection: "72b" or "74" (the paper column is that prediction)
  std::string note;
};

struct SuiteScene {
  std::string name;                 // directory name and error-table scene
  std::string case_file;            // relative to the suite file's directory's parent, or absolute
  std::string figure;               // paper figure ("10", ...) or "" for verification scenes
  bool exact = false;               // the reference is exact here (bands against it)
  std::vector<std::string> solvers; // empty: the suite's solvers
  std::vector<std::string> set, full_set;  // overrides (default resolution / --full)
  std::vector<PaperValue> paper;
};

// A quantity that compares two scenes, e.g. the tension / compression plastic speed ratio.
struct SuiteRatio {
  std::string quantity;
  std::string num_scene, num_wave, den_scene, den_wave;  // wave: a kind, e.g. "plastic"
  std::optional<double> paper;
  std::string note;
};

struct SuiteFigure {
  std::string name, title;
  std::vector<std::string> scenes;
  std::vector<double> times_ms;
};

struct Suite {
  std::string path;                 // the suite file
  std::string title;
  std::vector<std::string> solvers;
  std::vector<std::string> set, default_set, full_set;   // every job; then the resolution's
  std::map<std::string, std::vector<std::string>> solver_set;  // per solver
  SuiteTolerances tol;
  std::vector<SuiteScene> scenes;
  std::vector<SuiteRatio> ratios;
  std::vector<SuiteFigure> figures;
  std::string text;                 // the file as read (for the manifest)
};

// Reads and checks a suite file; InputError (file, key, value, reason) on bad input, including
// a case file that does not exist (a case that does not load with its overrides is an
// InputError of validate(), before any job runs).
Suite load_suite(const std::string& path);

// One (scene, solver) job after it ran.
struct JobResult {
  std::string scene, solver;
  std::string status = "pending";   // ok | failed | unavailable (solver not built)
  std::string message;              // failure diagnosis
  double wall_s = 0.0;
  RodResult result;                 // fields and statistics
  analysis::Measurements measured;  // waves, reflection, cross-correlation (analysis::measure)
  Scene resolved;                   // the job's scene after every override (what it ran)
  std::string reference;            // whether the reference is exact for the scene, and why
};

// One row of errors.csv.
struct ErrorRow {
  std::string scene, quantity, unit;
  std::optional<double> reference, mpm, mol, paper, bekker;
  // Relative differences; rel_to says against what ("reference", or "fronts" for the rows that
  // compare the measuring methods: there each solver's cross-correlation speed is compared with
  // its own front-tracking speed, and reference_rel_error the reference's with its exact speed).
  std::optional<double> reference_rel, mpm_rel, mol_rel, mpm_mol_rel;
  std::string rel_to;
  std::string band;                 // the acceptance band, in words ("" = reported only)
  std::optional<bool> pass;         // empty: no band applies
  std::string note;
};

struct ValidateOptions {
  bool full = false;
  int jobs = 0;                     // 0: std::thread::hardware_concurrency()
  std::vector<std::string> sets;    // command-line overrides, applied last to every job
  bool progress = false;            // draw a progress bar (stdout is a terminal)
  std::FILE* term = stdout;         // summary lines (nullptr: quiet)
  bool plots = true;                // run validation/plot_validation.py
  io::RunInfo info;
};

struct ValidationReport {
  std::vector<JobResult> jobs;
  std::vector<analysis::Comparison> compared;  // per suite scene (key empty: no job ran)
  std::vector<ErrorRow> rows;
  int bands_checked = 0, bands_failed = 0;
  std::vector<std::string> notes;
  std::string command_line;
  double wall_s = 0.0;              // jobs, measuring and figures
};

// Runs every job of the suite into stage.dir()/<scene>/<solver>/, measures, writes errors.csv,
// report.md, report.tex, suite.json and the figures into stage.dir(). Throws InputError for bad
// input (before any job runs); solver failures are recorded in the report.
ValidationReport run_validation(const Suite& suite, const ValidateOptions& opt, const io::OutputStage& stage);

// The suite's jobs and error table, without writing anything (stage == nullptr) or, as
// `smawave validate` does, with every output written into the stage. Bad input (a case that
// does not load with the suite's overrides) throws InputError before any job runs.
ValidationReport validate(const Suite& suite, const ValidateOptions& opt, const io::OutputStage* stage = nullptr);

// The key solver of a scene's jobs: the first of reference, mol, mpm that ran ("" if none).
std::string key_solver(const std::vector<const JobResult*>& scene_jobs);
// analysis::compare of every suite scene's finished jobs (the jobs' measurements, matched).
std::vector<analysis::Comparison> compare_jobs(const Suite& suite, const std::vector<JobResult>& jobs);

// The error table from finished jobs and their comparison (exposed for tests); reads only.
std::vector<ErrorRow> build_rows(const Suite& suite, const std::vector<JobResult>& jobs,
                                 const std::vector<analysis::Comparison>& compared, bool full);

void write_errors_csv(const std::filesystem::path& file, const std::vector<ErrorRow>& rows);
void write_report_md(const std::filesystem::path& file, const Suite& suite, const ValidationReport& rep, bool full);
void write_report_tex(const std::filesystem::path& file, const std::vector<ErrorRow>& rows);

}  // namespace smawave::workflows
