// smawave: stress waves in a NiTi shape-memory-alloy rod.
//
//   smawave point    CASE [--out DIR] [--set KEY=VALUE]...   one material point (Fig. 8, 14, 16)
//   smawave run      CASE [--out DIR] [--set ...] [--solver mpm|mol|reference]
//   smawave validate [SUITE] [--out DIR] [--jobs N] [--full] [--strict] [--set ...]
//   smawave study    work-precision|stability CASE [--out DIR] [--jobs N] [--full]
//   smawave sensitivity CASE --params KEY[,KEY...]   d quantity / d key by CVODES and by differences
//   smawave calibrate   CASE --params KEY[:LO:HI],... --target QUANTITY=VALUE[+-SIGMA]...
//   smawave keys     every case-file key with its unit
//
// Exit status: 0 success; 2 bad input (one line: file: key = value: reason); 3 a solver failed
// (with the solver's own diagnosis); 4 a subcommand that is not implemented yet; 5 validate
// --strict and an acceptance band failed; 6 a figure failed under --strict-plots (or validate
// --strict); 7 calibrate: the targets cannot be met (outputs written); 1 anything else.
// Nothing is written to --out unless the command succeeds.
//
// Layout: each subcommand has a function that declares its options (add_*) and one that runs it
// (cmd_*); main() parses and maps exceptions to exit statuses. Registry names (--solver,
// --integrator, --rod, --check) come from the registries, as the schema's choices do.
#include <cctype>
#include <chrono>
#include <cstdio>
#include <unistd.h>
#include <iostream>
#include <set>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "smawave/core/clock.hpp"
#include "smawave/calibrate/calibrate.hpp"
#include "smawave/core/error.hpp"
#include "smawave/core/progress.hpp"
#include "smawave/io/case.hpp"
#include "smawave/io/run_files.hpp"
#include "smawave/io/output.hpp"
#include "smawave/workflows/run.hpp"
#include "smawave/workflows/study.hpp"
#include "smawave/workflows/validate.hpp"
#include "smawave/point/integrator.hpp"
#include "smawave/rod/run.hpp"

namespace {

using namespace smawave;

struct Common {
  std::string input;
  std::string out;
  bool out_given = false;
  std::vector<std::string> sets;
  bool force = false;
  bool strict_plots = false;
  bool quiet = false;
};

void add_common(CLI::App* app, Common& c, const std::string& what, bool input_required) {
  auto* opt = app->add_option(what == "SUITE" ? "suite" : "case", c.input,
                              what == "SUITE" ? "suite file (default: validation/suite.toml)"
                                              : "case file (TOML), e.g. cases/fig10_three_wave.toml");
  if (input_required) opt->required();
  app->add_option("-o,--out", c.out, "output directory (default: out/<command>/<scene>); an earlier smawave "
                  "output there is replaced, any other non-empty folder is refused unless --force");
  app->add_flag("--force", c.force, "write into a non-empty --out folder that smawave did not write");
  app->add_flag("--strict-plots", c.strict_plots, "a figure that fails is an error (exit 6), not a warning");
  app->add_flag("-q,--quiet", c.quiet, "no progress line and no statistics on the terminal");
  app->add_option("-s,--set", c.sets,
                  "override a case key by its dotted path, e.g. --set material.E_A_MPa=60000 (repeatable)")
      ->take_all()
      ->allow_extra_args(false);
}

std::string lower(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// Every registry (choice key) with its names, for --help.
std::string registries_text() {
  std::string out = "Registries (the names each key takes; smawave keys KEY for details):\n";
  for (const auto& k : io::key_infos())
    if (!k.choices.empty())
      out += fmt::format("  {:<24} {}\n", k.path,
                         k.choices.size() > 8 ? fmt::format("{} ARKODE tables (smawave keys butcher_table)", k.choices.size())
                                              : fmt::format("{}", fmt::join(k.choices, ", ")));
  return out;
}

// `smawave keys [PATTERN]`: one block per key.
void print_keys(const std::string& pattern) {
  int shown = 0;
  for (const auto& k : io::key_infos()) {
    if (!pattern.empty() && lower(k.path).find(lower(pattern)) == std::string::npos) continue;
    ++shown;
    std::printf("%-34s %-16s %-8s default %s\n", k.path.c_str(), k.type.c_str(), k.unit.empty() ? "-" : k.unit.c_str(),
                k.default_text.empty() ? "(none)" : k.default_text.c_str());
    std::printf("    %s\n", k.description.c_str());
    if (!k.choices.empty()) std::printf("    choices: %s\n", fmt::format("{}", fmt::join(k.choices, ", ")).c_str());
  }
  if (shown == 0) throw InputError("", "keys", pattern, "no key contains this pattern (smawave keys lists all)");
}

// --out as given (an empty --out is bad input), or the default folder.
std::string out_dir(const CLI::App* app, const Common& c, const std::string& fallback) {
  if (app->count("--out") == 0) return fallback;
  if (c.out.empty()) throw InputError("", "--out", "\"\"", "must name a folder");
  return c.out;
}

// Figure failures: a warning each, or with strict an error (the caller exits 6, nothing written).
bool figures_failed(bool strict) {
  bool failed = false;
  for (const auto& f : io::figure_log())
    if (!f.ok) {
      std::fprintf(stderr, "smawave: %s: %s\n", strict ? "error" : "warning", f.message.c_str());
      failed = true;
    }
  return failed && strict;
}

std::string default_out(const std::string& command, const std::string& input) {
  std::string stem = input;
  if (auto slash = stem.find_last_of('/'); slash != std::string::npos) stem = stem.substr(slash + 1);
  if (auto dot = stem.rfind('.'); dot != std::string::npos) stem = stem.substr(0, dot);
  return "out/" + command + "/" + (stem.empty() ? command : stem);
}


// Every subcommand and the values its options fill.
struct Args {
  CLI::App* point = nullptr;
  CLI::App* run = nullptr;
  CLI::App* validate = nullptr;
  CLI::App* study = nullptr;
  CLI::App* sens = nullptr;
  CLI::App* cal = nullptr;
  CLI::App* keys = nullptr;
  Common point_c, run_c, val_c, study_c, sens_c, cal_c;
  std::string point_integrator, solver;
  int jobs = 0;  // validate and study
  bool full = false, strict = false;
  std::string study_kind, study_level = "all";
  std::vector<std::string> param_specs, target_specs;
  std::vector<double> strains;
  std::string sens_rod;
  double sens_step = 0.0;
  std::string cal_method = "lm", cal_check;
  int cal_iterations = 100;
  std::string key_pattern;
  bool key_template = false;
};

// Rod solvers' names (--solver), with extra names (--rod none) or without the reference (--check).
std::vector<std::string> rod_names(bool with_reference, const std::vector<std::string>& extra = {}) {
  std::vector<std::string> out;
  for (const auto& e : rod_solvers())
    if (with_reference || e.id != RodSolver::reference) out.emplace_back(e.name);
  out.insert(out.end(), extra.begin(), extra.end());
  return out;
}

void add_point_and_run(CLI::App& app, Args& a) {
  a.point = app.add_subcommand("point", "drive one material point through a strain or stress path; writes point.csv");
  add_common(a.point, a.point_c, "CASE", true);
  a.point->add_option("--integrator", a.point_integrator, "point integrator (same as --set solver.point_integrator=...)")
      ->check(CLI::IsMember(point_integrator_names()));
  a.run = app.add_subcommand("run", "run a rod scene; writes profiles.csv, gauges.csv, summary.json, manifest.json");
  add_common(a.run, a.run_c, "CASE", true);
  a.run->add_option("--solver", a.solver, "rod solver (same as --set solver.rod=...)")
      ->check(CLI::IsMember(rod_names(true)));
}

void add_validate_and_study(CLI::App& app, Args& a) {
  a.validate = app.add_subcommand("validate", "run the validation suite; writes errors.csv, report.md, figures");
  add_common(a.validate, a.val_c, "SUITE", false);
  a.validate->add_option("-j,--jobs", a.jobs, "scenes run in parallel (default: all cores)")->check(CLI::PositiveNumber);
  a.validate->add_flag("--full", a.full, "fine resolutions");
  a.validate->add_flag("--strict", a.strict, "exit 5 when an acceptance band fails (default: report it, exit 0)");
  a.study = app.add_subcommand("study", "work-precision and stability studies");
  a.study->add_option("kind", a.study_kind, "work-precision | stability")->required()->check(CLI::IsMember({"work-precision", "stability"}));
  add_common(a.study, a.study_c, "CASE", true);
  a.study->add_option("-j,--jobs", a.jobs, "runs in parallel (default: all cores)")->check(CLI::PositiveNumber);
  a.study->add_flag("--full", a.full, "the long study");
  a.study->add_option("--level", a.study_level, "point, rod or all (default all)")
      ->check(CLI::IsMember({"point", "rod", "all"}));
}

void add_sensitivity_and_calibrate(CLI::App& app, Args& a) {
  a.sens = app.add_subcommand("sensitivity", "d quantity / d parameter for every quantity the scene measures, by CVODES "
                                             "and by central differences of rod runs; writes sensitivity.csv, tornado charts");
  add_common(a.sens, a.sens_c, "CASE", true);
  a.sens->add_option("-p,--params", a.param_specs, "case keys to differentiate, e.g. material.E_A_MPa,rod.density_kg_m3")
      ->delimiter(',')->required();
  a.sens->add_option("--strains", a.strains, "strains of the point path's stress quantities (default 1/4, 1/2, 1 of point.strain_max)")
      ->delimiter(',');
  a.sens->add_option("--rod", a.sens_rod, "rod solver of the differences (default solver.rod; none: skip the rod runs)")
      ->check(CLI::IsMember(rod_names(true, {"none"})));
  a.sens->add_option("--step", a.sens_step, "relative difference step (default cbrt(solver.rtol) in [1e-4, 0.05])")
      ->check(CLI::Range(1e-8, 0.5));
  a.cal = app.add_subcommand("calibrate", "fit case keys to target quantities (GSL least squares on the exact "
                                          "reference); writes calibration.json, residuals.csv, fitted.toml, fit.png");
  add_common(a.cal, a.cal_c, "CASE", true);
  a.cal->add_option("-p,--params", a.param_specs, "case keys to fit, KEY or KEY:LO:HI (bounds), comma separated")->delimiter(',');
  a.cal->add_option("-t,--target", a.target_specs, "QUANTITY=VALUE[+-SIGMA], repeatable, e.g. speed:austenite_elastic=3200+-50");
  a.cal->add_option("--method", a.cal_method, "trust-region method: lm (Levenberg-Marquardt, default) or lmaccel (with geodesic acceleration)")
      ->check(CLI::IsMember({"lm", "lmaccel"}));
  a.cal->add_option("--check", a.cal_check, "run this rod solver at the fitted values and report its measured quantities")
      ->check(CLI::IsMember(rod_names(false)));
  a.cal->add_option("--max-iterations", a.cal_iterations, "trust-region iterations (default 100)")->check(CLI::PositiveNumber);
}

void add_keys(CLI::App& app, Args& a) {
  a.keys = app.add_subcommand("keys", "every case-file key with its type, unit, default, choices and meaning");
  a.keys->add_option("pattern", a.key_pattern, "only keys containing PATTERN (case-insensitive), e.g. mol or E_A");
  a.keys->add_flag("--template", a.key_template, "print a complete commented case file with every default");
}

// What every command that writes a folder does last: figures, manifest, commit, notes.
struct Finish {
  io::RunInfo& info;
  double t0 = 0.0;  // wall_seconds() at the start (core/clock.hpp)
  int operator()(const io::LoadedCase& lc, io::OutputStage& stage, const std::vector<std::string>& notes,
                 bool strict_plots) const {
    if (figures_failed(strict_plots)) return 6;
    info.wall_s = wall_seconds() - t0;
    io::write_manifest(stage.file("manifest.json"), lc, info);
    stage.commit();
    std::fflush(stdout);  // the tables printed so far come before the notes when both go to one file
    for (const auto& n : notes) std::fprintf(stderr, "smawave: note: %s\n", n.c_str());
    std::printf("wrote %s (%.2f s)\n", stage.final_dir().c_str(), info.wall_s);
    return 0;
  }
};

int cmd_keys(const Args& a) {
  if (a.key_template) std::fputs(io::case_template().c_str(), stdout);
  else print_keys(a.key_pattern);
  return 0;
}

int cmd_point(const Args& a, const Finish& finish) {
  finish.info.command = "point";
  auto sets = a.point_c.sets;
  if (!a.point_integrator.empty()) sets.push_back("solver.point_integrator=\"" + a.point_integrator + "\"");
  const auto lc = io::load_case(a.point_c.input, sets);
  io::OutputStage stage(out_dir(a.point, a.point_c, default_out("point", a.point_c.input)), a.point_c.force);
  std::vector<std::string> notes;
  progress::enable(!a.point_c.quiet && ::isatty(STDERR_FILENO) != 0);
  const std::string stats = workflows::run_point(lc, stage, notes);
  progress::done();
  if (!a.point_c.quiet) std::fputs(stats.c_str(), stdout);
  return finish(lc, stage, notes, a.point_c.strict_plots);
}

int cmd_run(const Args& a, const Finish& finish) {
  finish.info.command = "run";
  auto sets = a.run_c.sets;
  if (!a.solver.empty()) sets.push_back("solver.rod=\"" + a.solver + "\"");
  const auto lc = io::load_case(a.run_c.input, sets);
  io::OutputStage stage(out_dir(a.run, a.run_c, default_out("run", a.run_c.input) + "/" + name_of(lc.scene.solver.rod)),
                        a.run_c.force);
  std::vector<std::string> notes;
  progress::enable(!a.run_c.quiet && ::isatty(STDERR_FILENO) != 0);
  const auto out = workflows::run_scene(lc, stage, notes);
  progress::done();
  const RodResult& r = out.result;
  std::printf("%s: %s (%s)\n%s", lc.scene.name.c_str(), r.solver.c_str(), r.method.c_str(),
              io::wave_table_text(out.measured).c_str());
  if (!a.run_c.quiet) std::fputs(io::run_statistics_text(r).c_str(), stdout);
  return finish(lc, stage, notes, a.run_c.strict_plots);
}

int cmd_validate(const Args& a, const Finish& finish) {
  io::RunInfo& info = finish.info;
  info.command = "validate";
  const std::string suite_file =
      a.val_c.input.empty() ? (io::source_dir() / "validation" / "suite.toml").string() : a.val_c.input;
  const auto suite = workflows::load_suite(suite_file);
  io::OutputStage stage(out_dir(a.validate, a.val_c, default_out("validate", suite_file)), a.val_c.force);
  workflows::ValidateOptions vo;
  vo.full = a.full;
  vo.jobs = a.jobs;
  vo.sets = a.val_c.sets;
  vo.progress = ::isatty(::fileno(stdout)) != 0;
  vo.info = info;
  const auto rep = workflows::run_validation(suite, vo, stage);
  std::size_t ran = 0;
  for (const auto& j : rep.jobs) ran += j.status == "ok";
  std::printf("%zu of %zu jobs ran; acceptance bands: %d checked, %d failed\n", ran, rep.jobs.size(),
              rep.bands_checked, rep.bands_failed);
  for (const auto& r : rep.rows)
    if (r.pass && !*r.pass)
      std::printf("  FAIL %s %s: %s (%s)\n", r.scene.c_str(), r.quantity.c_str(), r.band.c_str(), r.note.c_str());
  info.wall_s = wall_seconds() - finish.t0;
  io::LoadedCase suite_case;
  suite_case.scene.name = "validate";
  suite_case.scene.source = suite_file;
  suite_case.resolved_toml = suite.text;
  suite_case.resolved_json = "{}";
  if (figures_failed(a.strict || a.val_c.strict_plots)) return 6;
  io::write_manifest(stage.file("manifest.json"), suite_case, info);
  stage.commit();
  for (const auto& n : rep.notes) std::fprintf(stderr, "smawave: note: %s\n", n.c_str());
  std::printf("wrote %s (errors.csv, report.md, report.tex, figures; %.1f s)\n", stage.final_dir().c_str(),
              info.wall_s);
  return a.strict && rep.bands_failed > 0 ? 5 : 0;
}

calibrate::CaseSource source_of(const Common& c) {
  calibrate::CaseSource src;
  src.path = c.input;
  src.sets = c.sets;
  return src;
}

int cmd_sensitivity(const Args& a, const Finish& finish) {
  finish.info.command = "sensitivity";
  const auto src = source_of(a.sens_c);
  const auto lc = src.load();
  io::OutputStage stage(out_dir(a.sens, a.sens_c, default_out("sensitivity", a.sens_c.input)), a.sens_c.force);
  calibrate::SensitivityOptions so;
  so.point_strains = a.strains;
  so.rod = a.sens_rod;
  so.rel_step = a.sens_step;
  const auto t = calibrate::sensitivity(src, a.param_specs, so);
  calibrate::write_sensitivity(stage.dir().string(), t, lc.scene.output.plots);
  std::printf("%s: elasticities (p/q) dq/dp, step %.3g of each key\n", lc.scene.name.c_str(), t.rel_step);
  std::printf("%-34s %-28s %12s  %s\n", "quantity", "parameter", "elasticity", "method");
  for (const auto& r : t.rows)
    std::printf("%-34s %-28s %12.4g  %s\n", r.quantity.c_str(), r.parameter.c_str(), r.elasticity, r.method.c_str());
  return finish(lc, stage, t.notes, a.sens_c.strict_plots);
}

void print_fit(const io::LoadedCase& lc, const calibrate::Fit& fit) {
  std::printf("%s: %d iterations, %d evaluations (%s)\n", lc.scene.name.c_str(), fit.iterations, fit.evaluations,
              fit.stop_reason.c_str());
  for (const auto& p : fit.params)
    std::printf("  %-28s %12.6g -> %12.6g %s  +- %s\n", p.p.key.c_str(), p.initial, p.fitted, p.p.unit.c_str(),
                p.stderr_ ? fmt::format("{:.3g}", *p.stderr_).c_str() : "undetermined");
  for (const auto& r : fit.residuals)
    std::printf("  %-28s target %10.6g +- %-8.3g fitted %10.6g %s (%+.3g sigma)%s\n", r.target.quantity.c_str(),
                r.target.value, r.target.sigma, r.fitted, r.unit.c_str(), r.normalised, r.met ? "" : "  LEFT");
  for (const auto& c : fit.check)
    std::printf("  check %-22s %s: %s\n", c.quantity.c_str(), fit.check_solver.c_str(),
                c.rod ? fmt::format("{:.6g} {} (model {:.6g})", *c.rod, c.unit, c.model).c_str() : "not measured");
  std::printf("%s\n", fit.verdict.c_str());
}

int cmd_calibrate(const Args& a, const Finish& finish) {
  finish.info.command = "calibrate";
  const auto src = source_of(a.cal_c);
  const auto lc = src.load();
  const auto q = calibrate::calibration_question(lc, a.param_specs, a.target_specs);
  io::OutputStage stage(out_dir(a.cal, a.cal_c, default_out("calibrate", a.cal_c.input)), a.cal_c.force);
  calibrate::CalibrationOptions co;
  co.method = a.cal_method;
  co.check = a.cal_check;
  co.max_iterations = a.cal_iterations;
  const auto fit = calibrate::calibrate(src, q.params, q.targets, co);
  calibrate::write_calibration(stage.dir().string(), fit, src, lc.scene.output.plots);
  print_fit(lc, fit);
  const int rc = finish(lc, stage, {}, a.cal_c.strict_plots);
  return rc != 0 ? rc : fit.met ? 0 : 7;
}

struct StudyCounts {
  std::size_t runs = 0, rows = 0, failed = 0, inaccurate = 0;
};

StudyCounts run_study(const Args& a, const io::LoadedCase& lc, const io::OutputStage& stage,
                      std::vector<std::string>& notes) {
  workflows::StudyOptions opt;
  opt.jobs = a.jobs;
  opt.full = a.full;
  opt.level = a.study_level;
  opt.plots = lc.scene.output.plots;
  StudyCounts c;
  if (a.study_kind == "work-precision") {
    const auto rows = workflows::study_work_precision(lc, opt, stage, notes);
    c.rows = rows.size();
    // A run that serves two sweeps (the base tolerance at the base resolution) is one run
    // and a row in each sweep: count runs as the progress bar does.
    std::set<std::string> runs, failed_runs;
    for (const auto& r : rows) {
      const std::string key = fmt::format("{}|{}|{}|{}|{}|{}|{}", r.level, r.problem, r.solver, r.method,
                                          r.tolerance, r.dt, r.cells);
      runs.insert(key);
      if (r.failed) failed_runs.insert(key);
    }
    c.runs = runs.size();
    c.failed = failed_runs.size();
  } else {
    const auto rows = workflows::study_stability(lc, opt, stage, notes);
    c.runs = c.rows = rows.size();
    for (const auto& r : rows) {
      c.failed += r.outcome == "failed" ? 1 : 0;
      c.inaccurate += r.outcome == "inaccurate" ? 1 : 0;
    }
  }
  return c;
}

int cmd_study(const Args& a, const Finish& finish) {
  finish.info.command = "study " + a.study_kind;
  const auto lc = io::load_case(a.study_c.input, a.study_c.sets);
  io::OutputStage stage(out_dir(a.study, a.study_c, default_out("study", a.study_c.input) + "/" + a.study_kind),
                        a.study_c.force);
  std::vector<std::string> notes;
  const StudyCounts c = run_study(a, lc, stage, notes);
  std::printf("%s: %zu runs (%zu table rows), %zu failed, %zu inaccurate\n", finish.info.command.c_str(), c.runs,
              c.rows, c.failed, c.inaccurate);
  return finish(lc, stage, notes, a.study_c.strict_plots);
}

int dispatch(const Args& a, const Finish& finish) {
  if (a.keys->parsed()) return cmd_keys(a);
  if (a.point->parsed()) return cmd_point(a, finish);
  if (a.run->parsed()) return cmd_run(a, finish);
  if (a.validate->parsed()) return cmd_validate(a, finish);
  if (a.sens->parsed()) return cmd_sensitivity(a, finish);
  if (a.cal->parsed()) return cmd_calibrate(a, finish);
  if (a.study->parsed()) return cmd_study(a, finish);
  return 1;
}

// Parses the command line; returns -1 to go on, else the exit status (help, version, bad usage).
int parse(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // One line, like every other bad input.
    std::string what = e.what();
    for (auto& c : what)
      if (c == '\n') c = ' ';
    std::fprintf(stderr, "smawave: error: %s (see smawave --help)\n", what.c_str());
    return 2;
  }
  return -1;
}

// Runs the parsed command; every exception becomes its exit status and one line on stderr.
int run_command(const Args& a, const Finish& finish) {
  try {
    return dispatch(a, finish);
  } catch (const InputError& e) {
    std::fprintf(stderr, "smawave: error: %s\n", e.what());
    return 2;
  } catch (const SolverError& e) {
    std::fprintf(stderr, "smawave: solver failure: %s\n", e.what());
    return 3;
  } catch (const NotImplemented& e) {
    std::fprintf(stderr, "smawave: %s\n", e.what());
    return 4;
  } catch (const InternalError& e) {
    std::fprintf(stderr, "smawave: internal error (a bug, please report it): %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "smawave: error: %s\n", e.what());
    return 1;
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"smawave: stress waves in a NiTi shape-memory-alloy rod (Cui et al., Materials 2018)\n"
               "with an exact reference, an MPM rod and a method-of-lines rod on SUNDIALS."};
  app.require_subcommand(1);
  app.set_version_flag("-V,--version", "smawave " + io::version_string());
  app.footer(registries_text() +
             "Exit status: 0 ok, 2 bad input, 3 solver failure, 4 not implemented yet, 5 validate --strict: a band failed,\n"
             "6 a figure failed under --strict-plots, 7 calibrate: the targets cannot be met.");
  Args a;
  add_point_and_run(app, a);
  add_validate_and_study(app, a);
  add_sensitivity_and_calibrate(app, a);
  add_keys(app, a);
  if (const int rc = parse(app, argc, argv); rc >= 0) return rc;

  io::RunInfo info;
  info.start = std::chrono::system_clock::now();
  for (int i = 0; i < argc; ++i) info.argv.emplace_back(argv[i]);
  const Finish finish{info, wall_seconds()};
  return run_command(a, finish);
}
