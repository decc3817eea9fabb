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
#include "smawave/rod/mol.hpp"

namespace {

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
  for (const auto& k : smawave::io::key_infos())
    if (!k.choices.empty())
      out += fmt::format("  {:<24} {}\n", k.path,
                         k.choices.size() > 8 ? fmt::format("{} ARKODE tables (smawave keys butcher_table)", k.choices.size())
                                              : fmt::format("{}", fmt::join(k.choices, ", ")));
  return out;
}

// `smawave keys [PATTERN]`: one block per key.
void print_keys(const std::string& pattern) {
  int shown = 0;
  for (const auto& k : smawave::io::key_infos()) {
    if (!pattern.empty() && lower(k.path).find(lower(pattern)) == std::string::npos) continue;
    ++shown;
    std::printf("%-34s %-16s %-8s default %s\n", k.path.c_str(), k.type.c_str(), k.unit.empty() ? "-" : k.unit.c_str(),
                k.default_text.empty() ? "(none)" : k.default_text.c_str());
    std::printf("    %s\n", k.description.c_str());
    if (!k.choices.empty()) std::printf("    choices: %s\n", fmt::format("{}", fmt::join(k.choices, ", ")).c_str());
  }
  if (shown == 0) throw smawave::InputError("", "keys", pattern, "no key contains this pattern (smawave keys lists all)");
}

// --out as given (an empty --out is bad input), or the default folder.
std::string out_dir(const CLI::App* app, const Common& c, const std::string& fallback) {
  if (app->count("--out") == 0) return fallback;
  if (c.out.empty()) throw smawave::InputError("", "--out", "\"\"", "must name a folder");
  return c.out;
}

// Figure failures: a warning each, or with strict an error (the caller exits 6, nothing written).
bool figures_failed(bool strict) {
  bool failed = false;
  for (const auto& f : smawave::io::figure_log())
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

}  // namespace

int main(int argc, char** argv) {
  using namespace smawave;
  CLI::App app{"smawave: stress waves in a NiTi shape-memory-alloy rod (Cui et al., Materials 2018)\n"
               "with an exact reference, an MPM rod and a method-of-lines rod on SUNDIALS."};
  app.require_subcommand(1);
  app.set_version_flag("-V,--version", "smawave " + io::version_string());
  app.footer(registries_text() +
             "Exit status: 0 ok, 2 bad input, 3 solver failure, 4 not implemented yet, 5 validate --strict: a band failed,\n"
             "6 a figure failed under --strict-plots, 7 calibrate: the targets cannot be met.");

  Common point_c, run_c, val_c, study_c;
  auto* point = app.add_subcommand("point", "drive one material point through a strain or stress path; writes point.csv");
  add_common(point, point_c, "CASE", true);
  std::string point_integrator;
  point->add_option("--integrator", point_integrator, "point integrator (same as --set solver.point_integrator=...)")
      ->check(CLI::IsMember(point_integrator_names()));

  auto* run = app.add_subcommand("run", "run a rod scene; writes profiles.csv, gauges.csv, summary.json, manifest.json");
  add_common(run, run_c, "CASE", true);
  std::string solver;
  run->add_option("--solver", solver, "rod solver (same as --set solver.rod=...)")
      ->check(CLI::IsMember({"mpm", "mol", "reference"}));

  auto* validate = app.add_subcommand("validate", "run the validation suite; writes errors.csv, report.md, figures");
  add_common(validate, val_c, "SUITE", false);
  int jobs = 0;
  bool full = false;
  validate->add_option("-j,--jobs", jobs, "scenes run in parallel (default: all cores)")->check(CLI::PositiveNumber);
  validate->add_flag("--full", full, "fine resolutions");
  bool strict = false;
  validate->add_flag("--strict", strict, "exit 5 when an acceptance band fails (default: report it, exit 0)");

  auto* study = app.add_subcommand("study", "work-precision and stability studies");
  std::string study_kind;
  study->add_option("kind", study_kind, "work-precision | stability")->required()->check(CLI::IsMember({"work-precision", "stability"}));
  add_common(study, study_c, "CASE", true);
  study->add_option("-j,--jobs", jobs, "runs in parallel (default: all cores)")->check(CLI::PositiveNumber);
  study->add_flag("--full", full, "the long study");
  std::string study_level = "all";
  study->add_option("--level", study_level, "point, rod or all (default all)")
      ->check(CLI::IsMember({"point", "rod", "all"}));

  Common sens_c, cal_c;
  std::vector<std::string> param_specs, target_specs;
  std::vector<double> strains;
  auto* sens = app.add_subcommand("sensitivity", "d quantity / d parameter for every quantity the scene measures, by CVODES "
                                                 "and by central differences of rod runs; writes sensitivity.csv, tornado charts");
  add_common(sens, sens_c, "CASE", true);
  sens->add_option("-p,--params", param_specs, "case keys to differentiate, e.g. material.E_A_MPa,rod.density_kg_m3")
      ->delimiter(',')->required();
  sens->add_option("--strains", strains, "strains of the point path's stress quantities (default 1/4, 1/2, 1 of point.strain_max)")
      ->delimiter(',');
  std::string sens_rod;
  sens->add_option("--rod", sens_rod, "rod solver of the differences (default solver.rod; none: skip the rod runs)")
      ->check(CLI::IsMember({"mpm", "mol", "reference", "none"}));
  double sens_step = 0.0;
  sens->add_option("--step", sens_step, "relative difference step (default cbrt(solver.rtol) in [1e-4, 0.05])")
      ->check(CLI::Range(1e-8, 0.5));

  auto* cal = app.add_subcommand("calibrate", "fit case keys to target quantities (GSL least squares on the exact "
                                              "reference); writes calibration.json, residuals.csv, fitted.toml, fit.png");
  add_common(cal, cal_c, "CASE", true);
  cal->add_option("-p,--params", param_specs, "case keys to fit, KEY or KEY:LO:HI (bounds), comma separated")->delimiter(',');
  cal->add_option("-t,--target", target_specs, "QUANTITY=VALUE[+-SIGMA], repeatable, e.g. speed:austenite_elastic=3200+-50");
  std::string cal_method = "lm", cal_check;
  cal->add_option("--method", cal_method, "trust-region method: lm (Levenberg-Marquardt, default) or lmaccel (with geodesic acceleration)")
      ->check(CLI::IsMember({"lm", "lmaccel"}));
  cal->add_option("--check", cal_check, "run this rod solver at the fitted values and report its measured quantities")
      ->check(CLI::IsMember({"mpm", "mol"}));
  int cal_iterations = 100;
  cal->add_option("--max-iterations", cal_iterations, "trust-region iterations (default 100)")->check(CLI::PositiveNumber);

  auto* keys = app.add_subcommand("keys", "every case-file key with its type, unit, default, choices and meaning");
  std::string key_pattern;
  bool key_template = false;
  keys->add_option("pattern", key_pattern, "only keys containing PATTERN (case-insensitive), e.g. mol or E_A");
  keys->add_flag("--template", key_template, "print a complete commented case file with every default");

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

  io::RunInfo info;
  info.start = std::chrono::system_clock::now();
  for (int i = 0; i < argc; ++i) info.argv.emplace_back(argv[i]);
  const auto t0 = std::chrono::steady_clock::now();
  auto finish = [&](const io::LoadedCase& lc, io::OutputStage& stage, const std::vector<std::string>& notes,
                    bool strict_plots) {
    if (figures_failed(strict_plots)) return 6;
    info.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    io::write_manifest(stage.file("manifest.json"), lc, info);
    stage.commit();
    std::fflush(stdout);  // the tables printed so far come before the notes when both go to one file
    for (const auto& n : notes) std::fprintf(stderr, "smawave: note: %s\n", n.c_str());
    std::printf("wrote %s (%.2f s)\n", stage.final_dir().c_str(), info.wall_s);
    return 0;
  };

  try {
    if (keys->parsed()) {
      if (key_template) std::fputs(io::case_template().c_str(), stdout);
      else print_keys(key_pattern);
      return 0;
    }
    if (point->parsed()) {
      info.command = "point";
      auto sets = point_c.sets;
      if (!point_integrator.empty()) sets.push_back("solver.point_integrator=\"" + point_integrator + "\"");
      const auto lc = io::load_case(point_c.input, sets);
      io::OutputStage stage(out_dir(point, point_c, default_out("point", point_c.input)), point_c.force);
      std::vector<std::string> notes;
      progress::enable(!point_c.quiet && ::isatty(STDERR_FILENO) != 0);
      const std::string stats = workflows::run_point(lc, stage, notes);
      progress::done();
      if (!point_c.quiet) std::fputs(stats.c_str(), stdout);
      return finish(lc, stage, notes, point_c.strict_plots);
    }
    if (run->parsed()) {
      info.command = "run";
      auto sets = run_c.sets;
      if (!solver.empty()) sets.push_back("solver.rod=\"" + solver + "\"");
      const auto lc = io::load_case(run_c.input, sets);
      io::OutputStage stage(out_dir(run, run_c, default_out("run", run_c.input) + "/" + lc.scene.solver.rod), run_c.force);
      std::vector<std::string> notes;
      progress::enable(!run_c.quiet && ::isatty(STDERR_FILENO) != 0);
      const auto out = workflows::run_scene(lc, stage, notes);
      progress::done();
      const RodResult& r = out.result;
      std::printf("%s: %s (%s)\n%s", lc.scene.name.c_str(), r.solver.c_str(), r.method.c_str(),
                  io::wave_table_text(out.measured).c_str());
      if (!run_c.quiet) std::fputs(io::run_statistics_text(r).c_str(), stdout);
      return finish(lc, stage, notes, run_c.strict_plots);
    }
    if (validate->parsed()) {
      info.command = "validate";
      const std::string suite_file =
          val_c.input.empty() ? (io::source_dir() / "validation" / "suite.toml").string() : val_c.input;
      const auto suite = workflows::load_suite(suite_file);
      io::OutputStage stage(out_dir(validate, val_c, default_out("validate", suite_file)), val_c.force);
      workflows::ValidateOptions vo;
      vo.full = full;
      vo.jobs = jobs;
      vo.sets = val_c.sets;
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
      info.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      io::LoadedCase suite_case;
      suite_case.scene.name = "validate";
      suite_case.scene.source = suite_file;
      suite_case.resolved_toml = suite.text;
      suite_case.resolved_json = "{}";
      if (figures_failed(strict || val_c.strict_plots)) return 6;
      io::write_manifest(stage.file("manifest.json"), suite_case, info);
      stage.commit();
      for (const auto& n : rep.notes) std::fprintf(stderr, "smawave: note: %s\n", n.c_str());
      std::printf("wrote %s (errors.csv, report.md, report.tex, figures; %.1f s)\n", stage.final_dir().c_str(),
                  info.wall_s);
      return strict && rep.bands_failed > 0 ? 5 : 0;
    }
    auto source_of = [](const Common& c) {
      calibrate::CaseSource src;
      src.path = c.input;
      src.sets = c.sets;
      return src;
    };
    if (sens->parsed()) {
      info.command = "sensitivity";
      const auto src = source_of(sens_c);
      const auto lc = src.load();
      io::OutputStage stage(out_dir(sens, sens_c, default_out("sensitivity", sens_c.input)), sens_c.force);
      calibrate::SensitivityOptions so;
      so.point_strains = strains;
      so.rod = sens_rod;
      so.rel_step = sens_step;
      const auto t = calibrate::sensitivity(src, param_specs, so);
      calibrate::write_sensitivity(stage.dir().string(), t, lc.scene.output.plots);
      std::printf("%s: elasticities (p/q) dq/dp, step %.3g of each key\n", lc.scene.name.c_str(), t.rel_step);
      std::printf("%-34s %-28s %12s  %s\n", "quantity", "parameter", "elasticity", "method");
      for (const auto& r : t.rows)
        std::printf("%-34s %-28s %12.4g  %s\n", r.quantity.c_str(), r.parameter.c_str(), r.elasticity, r.method.c_str());
      return finish(lc, stage, t.notes, sens_c.strict_plots);
    }
    if (cal->parsed()) {
      info.command = "calibrate";
      const auto src = source_of(cal_c);
      const auto lc = src.load();
      const auto q = calibrate::calibration_question(lc, param_specs, target_specs);
      io::OutputStage stage(out_dir(cal, cal_c, default_out("calibrate", cal_c.input)), cal_c.force);
      calibrate::CalibrationOptions co;
      co.method = cal_method;
      co.check = cal_check;
      co.max_iterations = cal_iterations;
      const auto fit = calibrate::calibrate(src, q.params, q.targets, co);
      calibrate::write_calibration(stage.dir().string(), fit, src, lc.scene.output.plots);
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
      const int rc = finish(lc, stage, {}, cal_c.strict_plots);
      return rc != 0 ? rc : fit.met ? 0 : 7;
    }
    if (study->parsed()) {
      info.command = "study " + study_kind;
      const auto lc = io::load_case(study_c.input, study_c.sets);
      io::OutputStage stage(out_dir(study, study_c, default_out("study", study_c.input) + "/" + study_kind), study_c.force);
      workflows::StudyOptions opt;
      opt.jobs = jobs;
      opt.full = full;
      opt.level = study_level;
      opt.plots = lc.scene.output.plots;
      std::vector<std::string> notes;
      std::size_t n = 0, failed = 0, inaccurate = 0;
      std::size_t n_rows = 0;
      if (study_kind == "work-precision") {
        const auto rows = workflows::study_work_precision(lc, opt, stage, notes);
        n_rows = rows.size();
        // A run that serves two sweeps (the base tolerance at the base resolution) is one run
        // and a row in each sweep: count runs as the progress bar does.
        std::set<std::string> runs, failed_runs;
        for (const auto& r : rows) {
          const std::string key = fmt::format("{}|{}|{}|{}|{}|{}|{}", r.level, r.problem, r.solver, r.method,
                                              r.tolerance, r.dt, r.cells);
          runs.insert(key);
          if (r.failed) failed_runs.insert(key);
        }
        n = runs.size();
        failed = failed_runs.size();
      } else {
        const auto rows = workflows::study_stability(lc, opt, stage, notes);
        n = n_rows = rows.size();
        for (const auto& r : rows) {
          failed += r.outcome == "failed" ? 1 : 0;
          inaccurate += r.outcome == "inaccurate" ? 1 : 0;
        }
      }
      std::printf("%s: %zu runs (%zu table rows), %zu failed, %zu inaccurate\n", info.command.c_str(), n, n_rows,
                  failed, inaccurate);
      return finish(lc, stage, notes, study_c.strict_plots);
    }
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
  return 1;
}
