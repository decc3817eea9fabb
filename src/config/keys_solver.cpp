// [solver]: the rod solver and every variant and tolerance of the point, MPM, MOL and reference
// solvers. Every choice key reads its registry (point/integrator.hpp, rod/registry.hpp,
// rod/run.hpp, reference/reference.hpp): the names here are never spelled by hand.
#include "smawave/core/text.hpp"
#include "smawave/point/integrator.hpp"
#include "smawave/reference/reference.hpp"
#include "smawave/rod/registry.hpp"
#include "smawave/rod/run.hpp"
#include "schema.hpp"

namespace smawave::config::detail {

namespace {
using S = Scene;
constexpr double MPa = 1e6;

// Every ARKODE table, DIRK then ERK.
std::vector<std::string> table_choices() {
  auto tables = arkode_table_names(true);
  const auto& erk = arkode_table_names(false);
  tables.insert(tables.end(), erk.begin(), erk.end());
  return tables;
}

// "arkode-dirk, arkode-erk or cvode-bdf": the integrators that solver.point_batch batches.
std::string batchable_integrators() {
  const auto names = names_where(point_integrators(), [](const auto& e) { return e.traits.batchable; });
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i)
    out += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + names[i];
  return out;
}

// "ssp, split, local": the MOL integrators with (or without) a fixed step.
std::string mol_integrators_where(bool fixed_step) {
  std::string out;
  for (const auto& n : names_where(mol_integrators(), [&](const auto& e) { return e.traits.fixed_step == fixed_step; }))
    out += (out.empty() ? "" : ", ") + n;
  return out;
}

void add_solver_choice_and_tolerances(std::vector<Key>& k) {
  k.push_back(choice("solver", "rod", "rod solver: material point method, method of lines, or the exact reference",
                     std::function([](S& s) -> RodSolver& { return s.solver.rod; }), rod_solvers()));
  k.push_back(choice("solver", "point_integrator",
                     "integrator of the constitutive ODE at each material point (MPM rod, point paths)",
                     std::function([](S& s) -> PointMethod& { return s.solver.point_integrator; }),
                     point_integrators()));
  k.push_back(choice("solver", "mol_integrator",
                     "time integrator of the method-of-lines rod (local: SSP at the CFL step, flowing cells relaxed per cell)",
                     std::function([](S& s) -> MolIntegrator& { return s.solver.mol_integrator; }),
                     mol_integrators()));
  k.push_back(choice("solver", "mol_ssp",
                     "SSP Runge-Kutta table of mol_integrator = ssp, split or local (auto: ssprk33 for split with its step limit on an inelastic scene, ssprk104 otherwise)",
                     std::function([](S& s) -> MolSsp& { return s.solver.mol_ssp; }), mol_ssp_tables()));
  k.push_back(number("solver", "mol_split_cfl",
                     "-, largest c_max h / dx of mol_integrator = split's step while cells flow (0: the SSP step; docs/mol.md)",
                     [](S& s) -> double& { return s.solver.mol_split_cfl; }, 1.0, nonnegative));
  k.push_back(number("solver", "rtol", "-, relative tolerance (rod integrator and point integrator)",
                     [](S& s) -> double& { return s.solver.rtol; }, 1.0, positive));
  k.push_back(number("solver", "atol", "-, absolute tolerance of the rod integrator (scaled unknowns)",
                     [](S& s) -> double& { return s.solver.atol; }, 1.0, positive));
  k.push_back(number("solver", "point_rtol", "-, relative tolerance of the point integrator",
                     [](S& s) -> double& { return s.solver.point.rtol; }, 1.0, positive));
  k.push_back(number("solver", "point_atol_stress_MPa", "MPa, point integrator absolute tolerance on stresses",
                     [](S& s) -> double& { return s.solver.point.atol[0]; }, MPa, positive));
  k.push_back(number("solver", "point_atol_strain", "-, point integrator absolute tolerance on strains",
                     [](S& s) -> double& { return s.solver.point.atol[1]; }, 1.0, positive));
}

void add_point_integrator_keys(std::vector<Key>& k) {
  k.push_back(text("solver", "butcher_table",
                     "ARKODE table name for arkode-dirk (a DIRK table) or arkode-erk (an ERK table); empty: default",
                     [](S& s) -> std::string& { return s.solver.point.butcher_table; }, {}));
  k.back().choices = table_choices();  // checked against the integrator's family at load (load.cpp)
  k.push_back(integer("solver", "order", "ARKODE method order 2..5 (0: default)",
                      [](S& s) -> int& { return s.solver.point.order; }, 0));
  k.push_back(number("solver", "fixed_step_us", "us, fixed internal step of the point integrator (0: adaptive)",
                     [](S& s) -> double& { return s.solver.point.fixed_step; }, 1e-6, nonnegative));
  k.push_back(integer("solver", "max_iters", "iteration limit of semi-implicit and return-map",
                      [](S& s) -> int& { return s.solver.point.max_iters; }, 1));
  k.push_back(integer("solver", "max_substeps", "sub-step budget per call of semi-implicit and return-map (step halvings)",
                      [](S& s) -> int& { return s.solver.point.max_substeps; }, 1));
  k.push_back(number("solver", "iter_tol", "-, convergence tolerance (eq. 46 err; Newton)",
                     [](S& s) -> double& { return s.solver.point.iter_tol; }, 1.0, positive));
  k.push_back(boolean("solver", "rootfinding", "locate flow switching and n = 1 by rootfinding",
                      [](S& s) -> bool& { return s.solver.point.rootfinding; }));
  k.push_back(boolean("solver", "point_batch",
                      "MPM with " + batchable_integrators() + ": the inelastic points of a step in a few SUNDIALS "
                      "solves, one per group of similar own steps (task-local Newton, worst-point error control, "
                      "no rootfinding; default false: one solve per point)",
                      [](S& s) -> bool& { return s.solver.point.batch; }));
}

void add_mpm_keys(std::vector<Key>& k) {
  k.push_back(choice("solver", "mpm_update", "MPM update order: update stress last, first, or modified USL",
                     std::function([](S& s) -> MpmUpdate& { return s.solver.mpm_update; }), mpm_updates()));
  k.push_back(choice("solver", "mpm_shape", "MPM shape functions: linear hats, GIMP, quadratic B-splines",
                     std::function([](S& s) -> MpmShape& { return s.solver.mpm_shape; }), mpm_shapes()));
  k.push_back(choice("solver", "mpm_traction",
                     "how the MPM rod applies the end traction: surface (at the rod's current end), layers (eq. 48) "
                     "or the boundary node",
                     std::function([](S& s) -> MpmTraction& { return s.solver.mpm_traction; }), mpm_tractions()));
  k.push_back(integer("solver", "mpm_traction_layers", "h of eq. (48)",
                      [](S& s) -> int& { return s.solver.mpm_traction_layers; }, 1));
  k.push_back(choice("solver", "mpm_strain", "reference (dv/dX, small strain) | current (dv/dx, eq. 61)",
                     std::function([](S& s) -> MpmStrain& { return s.solver.mpm_strain; }), mpm_strains()));
  k.push_back(boolean("solver", "mpm_skip_rest",
                      "MPM: skip the particles ahead of the first wave, still at rest (the same result up to round-off; "
                      "default true; false: every particle every step, the kernel's throughput)",
                      [](S& s) -> bool& { return s.solver.mpm_skip_rest; }));
  k.push_back(number("solver", "mpm_pic", "-, PIC fraction of the MPM particle velocity update (0: FLIP)",
                     [](S& s) -> double& { return s.solver.mpm_pic; }, 1.0,
                     [](double v) { return v >= 0.0 && v <= 1.0 ? std::string{} : std::string{"must be in [0, 1]"}; }));
  k.push_back(number("solver", "mpm_viscosity_linear", "-, linear artificial viscosity c_L of the MPM rod",
                     [](S& s) -> double& { return s.solver.mpm_viscosity_linear; }, 1.0, nonnegative));
  k.push_back(number("solver", "mpm_viscosity_quadratic", "-, quadratic artificial viscosity c_Q of the MPM rod",
                     [](S& s) -> double& { return s.solver.mpm_viscosity_quadratic; }, 1.0, nonnegative));
  k.push_back(number("solver", "mpm_hourglass",
                     "-, hourglass control of the MPM GIMP domains (MUSL): fraction of the corner shift that evens out "
                     "zigzagging neighbouring particle stresses beyond the local gradient; 0 = off (default 0.35 with "
                     "GIMP and MUSL on a scene with an inelastic flow, else 0)",
                     [](S& s) -> double& { return s.solver.mpm_hourglass; }, 1.0,
                     [](double v) { return v >= 0.0 && v <= 0.75 ? std::string{} : std::string{"must be in [0, 0.75] (stable below 0.75)"}; }));
  k.push_back(number("solver", "mpm_viscosity_extrema", "-, extra linear viscosity c_E of the MPM rod, only next to a local extremum of the grid velocity (ringing)",
                     [](S& s) -> double& { return s.solver.mpm_viscosity_extrema; }, 1.0, nonnegative));
  k.push_back(number("solver", "mpm_viscosity_martensite",
                     "-, extra linear viscosity c_X of the MPM rod on the particles of martensite at rest (weighted by "
                     "saturation and by the last step's inelastic share; ringing behind composite shocks)",
                     [](S& s) -> double& { return s.solver.mpm_viscosity_martensite; }, 1.0, nonnegative));
  k.push_back(number("solver", "mpm_cell_mix",
                     "-, fraction of the intra-cell difference of the MPM particles' constitutive state removed per step "
                     "(0: off, 1: one state per reference cell; default 0.5 with GIMP and MUSL on an inelastic scene, else 0)",
                     [](S& s) -> double& { return s.solver.mpm_cell_mix; }, 1.0,
                     [](double v) { return v >= 0.0 && v <= 1.0 ? std::string{} : std::string{"must be in [0, 1]"}; }));
  k.push_back(integer("solver", "threads",
                      "threads of the MPM particle passes (the same results for any number; 1: none)",
                      [](S& s) -> int& { return s.solver.threads; }, 1, 256));
  k.push_back(boolean("solver", "force_dt", "allow a time step above the stable limit (studies)",
                      [](S& s) -> bool& { return s.solver.force_dt; }));
  k.push_back(number("solver", "dt_us", "us, MPM time step (0: from the CFL condition)",
                     [](S& s) -> double& { return s.solver.dt; }, 1e-6, nonnegative));
}

void add_mol_and_reference_keys(std::vector<Key>& k) {
  k.push_back(choice("solver", "mol_scheme", "MOL reconstruction: godunov (1st order) or muscl (2nd order)",
                     std::function([](S& s) -> MolScheme& { return s.solver.mol_scheme; }), mol_schemes()));
  k.push_back(choice("solver", "mol_limiter",
                     "MOL slope limiter of the muscl reconstruction: hybrid = superbee where no cell of the stencil "
                     "has flowed, else vanleer; auto = superbee on an elastic scene, else vanleer",
                     std::function([](S& s) -> MolLimiter& { return s.solver.mol_limiter; }), mol_limiters()));
  k.push_back(number("solver", "mol_atol_stress_MPa", "MPa, MOL absolute tolerance on stresses (0: atol times the load)",
                     [](S& s) -> double& { return s.solver.mol_atol_stress; }, MPa, nonnegative));
  k.push_back(number("solver", "mol_atol_velocity_m_per_s", "m/s, MOL absolute tolerance on velocities (0: scaled atol)",
                     [](S& s) -> double& { return s.solver.mol_atol_velocity; }, 1.0, nonnegative));
  k.push_back(number("solver", "mol_atol_strain", "-, MOL absolute tolerance on strains (0: scaled atol)",
                     [](S& s) -> double& { return s.solver.mol_atol_strain; }, 1.0, nonnegative));
  k.push_back(integer("solver", "mol_order", "ARKODE method order of the MOL integrator (0: default)",
                      [](S& s) -> int& { return s.solver.mol_order; }, 0));
  {
    Key ms{"solver", "mol_max_steps", Type::integer,
           "step budget of one MOL run (0: 20 x (" + mol_integrators_where(true) + ") or 100 x (" +
               mol_integrators_where(false) + ") the CFL step count, at least 5000)", {}, {}};
    ms.set = [](Scene& s, const toml::node& n) {
      auto i = n.as_integer();
      if (!i || i->get() < 0) throw KeyError{"solver.mol_max_steps", node_text(n), "must be an integer >= 0"};
      s.solver.mol_max_steps = static_cast<long>(i->get());
    };
    ms.get = [](const Scene& s, toml::table& t) {
      t.insert_or_assign("mol_max_steps", static_cast<int64_t>(s.solver.mol_max_steps));
    };
    k.push_back(std::move(ms));
  }
  k.push_back(choice("solver", "backbone", "stress-strain backbone of the exact reference: driven at the nominal rate, or rate independent",
                     std::function([](S& s) -> Backbone& { return s.solver.backbone; }), backbones()));
  k.push_back(integer("solver", "reference_segments", "polygon segments of the reference backbone",
                      [](S& s) -> int& { return s.solver.reference_segments; }, 1));
}

}  // namespace

void add_solver_keys(std::vector<Key>& k) {
  add_solver_choice_and_tolerances(k);
  add_point_integrator_keys(k);
  add_mpm_keys(k);
  add_mol_and_reference_keys(k);
}

}  // namespace smawave::config::detail
