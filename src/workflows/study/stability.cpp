// The stability study (include/smawave/workflows/study.hpp): one parameter at a time away from
// the case (time step / CFL, overstress scale, exponent, tolerance); each run is ok, inaccurate
// or failed.
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "smawave/rod/mol.hpp"
#include "internal.hpp"

namespace smawave::workflows {

namespace {

using namespace study;

struct Sweeps {
  std::vector<std::string> pmethods, mmethods;
  std::vector<double> dts, cfls, zs, ns, stols;
  int cells = 0;
  double macro = 0.0;
};

Sweeps sweeps_of(const io::LoadedCase& lc, const StudyOptions& opt, bool elastic) {
  const bool full = opt.full;
  Sweeps w;
  w.pmethods = or_all(opt.point_methods, point_integrator_names());
  w.mmethods = or_all(opt.mol_methods, mol_integrator_names());
  w.dts = pick(opt.stab_steps, {1e-8, 1e-7, 1e-6, 1e-5}, {1e-9, 3e-9, 1e-8, 3e-8, 1e-7, 3e-7, 1e-6, 3e-6, 1e-5}, full);
  w.cfls = pick(opt.stab_cfl, {0.25, 0.5, 0.9, 1.0, 1.05, 1.2, 1.5, 2.0},
                {0.1, 0.25, 0.5, 0.75, 0.9, 0.95, 1.0, 1.02, 1.05, 1.1, 1.2, 1.5, 2.0, 3.0}, full);
  w.zs = elastic ? std::vector<double>{}
                 : pick(opt.stab_z_scales, {1.0, 0.1, 0.01, 0.001}, {1.0, 0.3, 0.1, 0.03, 0.01, 0.003, 0.001}, full);
  w.ns = elastic ? std::vector<double>{}
                 : pick(opt.stab_n, {3.0, 5.0, 10.0, 20.0}, {2.0, 3.0, 4.0, 5.0, 7.0, 10.0, 15.0, 20.0, 30.0}, full);
  w.stols = pick(opt.stab_tolerances, {1e-2, 1e-4, 1e-6, 1e-8},
                 {1e-1, 1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10}, full);
  w.cells = opt.stab_cells > 0 ? opt.stab_cells : std::min(lc.scene.rod.cells, full ? 200 : 100);
  w.macro = opt.macro_step;
  return w;
}

// Physics variants: 0 = the case; then one per z_scale and n (the case's own value re-uses 0).
struct Variant {
  std::string parameter;
  double value;
  MaterialParams mat;
};
struct Sweep {
  std::string parameter;
  double value;
  std::size_t variant;
};
struct PJob {
  std::string method, parameter;
  double value;
  std::size_t variant;
  PointIntegratorOptions o;
  double dt;
  PathOut out;
};
struct RJob {
  RodSolver solver;
  std::string method, parameter;
  double value;
  std::size_t variant;  // physics variant (MOL); MPM: 0
  Scene scene;
  RodOut out;
};

// Everything the study runs, and the results the tasks fill in (sized before any task exists).
struct Plan {
  Sweeps w;
  Scene base;
  std::vector<Variant> variants;
  std::vector<Sweep> physics_sweeps;
  PointProblem pp;
  double dt_ref = 0.0;
  std::vector<PathOut> pref;
  std::vector<std::string> pref_what;
  std::vector<PJob> pjobs;
  // References: per physics variant a tight MOL (bdf, then imex) at the same cells; MPM: cfl 0.1.
  std::vector<RodOut> mol_ref;
  std::vector<std::string> mol_ref_what;
  RodOut mpm_ref;
  std::vector<RJob> rjobs;

  std::size_t variant_of(const std::string& par, double v) {
    MaterialParams m = base.material;
    if (par == "z_scale") {
      m.Z1 *= v;
      m.Z2 *= v;
    } else {
      m.n1 = m.n2 = v;
    }
    if (m.Z1 == base.material.Z1 && m.Z2 == base.material.Z2 && m.n1 == base.material.n1 && m.n2 == base.material.n2)
      return 0;
    variants.push_back({par, v, m});
    return variants.size() - 1;
  }
};

void plan_point(Plan& p, const StudyOptions& opt) {
  p.pp = point_problem(p.base, opt.point_strain_max);
  p.pref.resize(p.variants.size());
  p.pref_what.resize(p.variants.size());
  for (const auto& m : p.w.pmethods) {
    const PointIntegratorOptions defaults = point_options(p.base.solver.point, p.base.solver.point.rtol);
    for (double dt : p.w.dts) {
      PointIntegratorOptions o = defaults;
      if (is_arkode(m)) o.fixed_step = dt;  // one internal step per call: the method's own stability
      p.pjobs.push_back({m, "dt_us", dt * 1e6, 0, o, dt, {}});
    }
    for (const auto& sw : p.physics_sweeps) p.pjobs.push_back({m, sw.parameter, sw.value, sw.variant, defaults, p.w.macro, {}});
    for (double tol : p.w.stols) {
      PointIntegratorOptions o = defaults;
      if (is_fixed_step(m))
        o.iter_tol = tol;
      else
        o = point_options(p.base.solver.point, tol);
      p.pjobs.push_back({m, is_fixed_step(m) ? "iter_tol" : "rtol", tol, 0, o, p.w.macro, {}});
    }
  }
}

void plan_rod(Plan& p, const StudyOptions& opt) {
  const Scene& base = p.base;
  p.mol_ref.resize(p.w.mmethods.empty() ? 0 : p.variants.size());
  p.mol_ref_what.resize(p.mol_ref.size());
  for (double c : p.w.cfls) {
    Scene s = with_mpm(base, name_of(base.solver.point_integrator), p.w.cells, [c](Scene& e) {
      e.rod.cfl = c;
      e.solver.force_dt = true;
    });
    p.rjobs.push_back({RodSolver::mpm, name_of(base.solver.point_integrator), "cfl", c, 0, s, {}});
  }
  for (const auto& m : p.w.mmethods) {
    for (const auto& sw : p.physics_sweeps) {
      Scene s = with_mol(base, m, p.w.cells, base.solver.rtol, [&](Scene& e) {
        e.material = p.variants[sw.variant].mat;
        e.solver.mol_max_steps = opt.mol_step_budget;
      });
      p.rjobs.push_back({RodSolver::mol, m, sw.parameter, sw.value, sw.variant, s, {}});
    }
    for (double tol : p.w.stols) {
      Scene s = with_mol(base, m, p.w.cells, tol, [&](Scene& e) { e.solver.mol_max_steps = opt.mol_step_budget; });
      p.rjobs.push_back({RodSolver::mol, m, "rtol", tol, 0, s, {}});
    }
  }
}

void point_tasks(Plan& p, const StudyOptions& opt, std::vector<Task>& tasks) {
  for (std::size_t v = 0; v < p.pref.size(); ++v)
    tasks.push_back({fmt::format("point reference {}={:g}", p.variants[v].parameter, p.variants[v].value), [&p, v] {
                       PointProblem q = p.pp;
                       q.material = p.variants[v].mat;
                       p.pref[v] = converged_path(q, p.dt_ref, 1e-10, p.pref_what[v]);
                       return short_status(p.pref[v].failed, p.pref_what[v]);
                     }});
  for (auto& j : p.pjobs)
    tasks.push_back({fmt::format("point {} {}={:g}", j.method, j.parameter, j.value), [&p, &opt, pj = &j] {
                       PointProblem q = p.pp;
                       q.material = p.variants[pj->variant].mat;
                       pj->out = drive_path(q, pj->method, pj->o, pj->dt, 1, opt.point_step_budget);
                       return short_status(pj->out.failed, pj->out.message);
                     }});
}

void rod_tasks(Plan& p, std::vector<Task>& tasks) {
  for (std::size_t v = 0; v < p.mol_ref.size(); ++v)
    tasks.push_back({fmt::format("rod mol reference {}={:g}", p.variants[v].parameter, p.variants[v].value), [&p, v] {
                       std::string fails;
                       for (const char* m : {"bdf", "imex"}) {
                         const Scene s = with_mol(p.base, m, p.w.cells, 1e-8,
                                                  [&](Scene& e) { e.material = p.variants[v].mat; });
                         p.mol_ref[v] = run_rod_safely(s);
                         if (!p.mol_ref[v].failed) {
                           p.mol_ref_what[v] = fmt::format("mol {} rtol 1e-8, {} cells", m, p.w.cells);
                           return std::string("ok");
                         }
                         fails += std::string(fails.empty() ? "" : "; ") + m + ": " + p.mol_ref[v].message;
                       }
                       p.mol_ref_what[v] = "no converged reference (" + fails + ")";
                       return "failed: " + p.mol_ref_what[v];
                     }});
  tasks.push_back({"rod mpm reference cfl=0.1", [&p] {
                     const Scene s = with_mpm(p.base, name_of(p.base.solver.point_integrator), p.w.cells,
                                              [](Scene& e) { e.rod.cfl = 0.1; });
                     p.mpm_ref = run_rod_safely(s);
                     return short_status(p.mpm_ref.failed, p.mpm_ref.message);
                   }});
  for (auto& j : p.rjobs)
    tasks.push_back({fmt::format("rod {} {} {}={:g}", name_of(j.solver), j.method, j.parameter, j.value), [rj = &j] {
                       rj->out = run_rod_safely(rj->scene);
                       return short_status(rj->out.failed, rj->out.message);
                     }});
}

void classify(StabilityRow& r, bool failed, const std::string& msg, double err, bool have_ref,
              const std::string& ref_what, double band) {
  if (failed) {
    r.outcome = "failed";
    r.message = msg;
  } else if (!have_ref || std::isnan(err)) {
    r.outcome = "ok";
    r.message = "finite; no converged reference to measure the error (" + ref_what + ")";
  } else {
    r.error = err;
    r.outcome = err > band ? "inaccurate" : "ok";
    r.message = fmt::format("error {:.3g} against {}", err, ref_what);
  }
}

StabilityRow point_row(const Plan& p, const PJob& j, double band) {
  StabilityRow r;
  r.level = "point";
  r.solver = "point";
  r.method = j.method;
  r.parameter = j.parameter;
  r.value = j.value;
  const PathOut& ref = p.pref[j.variant];
  classify(r, j.out.failed, j.out.message, path_error(j.out, ref), !ref.failed, p.pref_what[j.variant], band);
  if (!j.out.failed) {
    r.cpu_s = j.out.cpu_best;
    r.rhs_evals = static_cast<double>(j.out.stats.rhs_evals);
    r.steps = static_cast<double>(j.out.stats.steps);
  }
  return r;
}

StabilityRow rod_row(const Plan& p, const RJob& j, double band) {
  StabilityRow r;
  r.level = "rod";
  r.solver = name_of(j.solver);
  r.method = j.method;
  r.parameter = j.parameter;
  r.value = j.value;
  const RodOut& ref = j.solver == RodSolver::mpm ? p.mpm_ref : p.mol_ref[j.variant];
  const std::string what = j.solver == RodSolver::mpm ? (p.mpm_ref.failed ? "mpm cfl 0.1 failed: " + p.mpm_ref.message
                                                                 : fmt::format("mpm cfl 0.1, {} cells", p.w.cells))
                                             : p.mol_ref_what[j.variant];
  classify(r, j.out.failed, j.out.message, rod_error_total(j.out, ref, j.scene), !ref.failed, what, band);
  r.cpu_s = j.out.cpu;
  if (!j.out.failed) {
    r.rhs_evals = rod_rhs(j.out.r, j.solver);
    r.steps = stat(j.out.r, "steps");
  }
  return r;
}

}  // namespace

std::vector<StabilityRow> study_stability(const io::LoadedCase& lc, const StudyOptions& opt, const io::OutputStage& stage,
                                          std::vector<std::string>& notes) {
  const Levels lv = levels(lc, opt, notes);
  const bool elastic = lc.scene.physics.elastic();
  if (elastic) notes.push_back("study: the scene is elastic: the stiffness sweeps (z_scale, n) are skipped");
  Plan p;
  p.w = sweeps_of(lc, opt, elastic);
  p.base = study_scene(lc.scene);
  p.variants = {{"case", 1.0, p.base.material}};
  for (double z : p.w.zs) p.physics_sweeps.push_back({"z_scale", z, p.variant_of("z_scale", z)});
  for (double n : p.w.ns) p.physics_sweeps.push_back({"n", n, p.variant_of("n", n)});
  p.dt_ref = p.w.macro;
  for (double dt : p.w.dts) p.dt_ref = std::min(p.dt_ref, dt);
  if (lv.point) plan_point(p, opt);
  if (lv.rod) plan_rod(p, opt);

  std::vector<Task> tasks;
  if (lv.point) point_tasks(p, opt, tasks);
  if (lv.rod) rod_tasks(p, tasks);
  run_tasks(tasks, opt.jobs, opt.progress);

  std::vector<StabilityRow> rows;
  for (const auto& j : p.pjobs) rows.push_back(point_row(p, j, opt.band));
  for (const auto& j : p.rjobs) rows.push_back(rod_row(p, j, opt.band));
  write_stability_csv(stage.file("stability.csv"), rows);
  plot(stage, "stability", opt);
  return rows;
}

}  // namespace smawave::workflows
