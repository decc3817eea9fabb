#pragma once
// A scene: everything a case file says, as typed SI values. The config layer reads TOML into it
// (and keeps the fully resolved TOML for the manifest); solvers read only this struct, whose
// values are checked at load (src/config) and are not checked again.
//
// The choices are enums, not strings. Each enum's registry (its names, traits and what runs it)
// lives in the family's own layer: PointMethod in point/integrator.hpp, the rod families below in
// rod/registry.hpp, Backbone in reference/reference.hpp; name_of(value) prints a value back.
#include <span>
#include <string>
#include <vector>

#include "smawave/core/history.hpp"
#include "smawave/core/registry.hpp"
#include "smawave/material/params.hpp"
#include "smawave/point/driver.hpp"
#include "smawave/point/integrator.hpp"

namespace smawave {

struct RodGeometry {
  double length = 1.0;        // m
  double density = 6450.0;    // kg/m^3 (not given by the paper; docs/model.md)
  int cells = 400;            // MOL cells, and MPM background cells
  int particles_per_cell = 2; // MPM
  double cfl = 0.5;           // safety factor on the stable time step
  double area = 1.0;          // m^2 (1D: results are per unit area)
};

enum class LoadKind { traction, velocity };
std::span<const NamedChoice<LoadKind>> load_kinds();  // loading.kind: "traction", "velocity"
inline std::span<const NamedChoice<LoadKind>> registry_of(LoadKind) { return load_kinds(); }

// The rod solvers and their variants (registries: rod/registry.hpp, reference/reference.hpp).
enum class RodSolver { mpm, mol, reference };
enum class MolIntegrator { erk, imex, mri, bdf, ssp, split, local };
enum class MolScheme { godunov, muscl };
// automatic ("auto"): superbee on an elastic scene, vanleer otherwise (docs/mol.md)
enum class MolLimiter { minmod, mc, vanleer, superbee, hybrid, automatic };
enum class MolSsp { automatic, ssprk104, ssprk33 };
enum class MpmUpdate { usl, usf, musl };
enum class MpmShape { linear, gimp, bspline2 };
enum class MpmTraction { surface, layers, boundary_node };
enum class MpmStrain { reference, current };
enum class Backbone { driven, rate_independent };
enum class FieldFormat { none, hdf5 };

struct Loading {
  LoadKind kind = LoadKind::traction;
  History history;  // Pa (traction) or m/s (velocity), applied at x = L
};

struct SolverOptions {
  RodSolver rod = RodSolver::mpm;
  PointMethod point_integrator = PointMethod::return_map;
  MolIntegrator mol_integrator = MolIntegrator::local;  // docs/mol.md: why local
  PointIntegratorOptions point;               // rtol/atol also used by the point integrator
  double rtol = 1e-6;                         // rod-level (MOL) tolerances
  double atol = 1e-9;                         // rod-level scalar absolute tolerance (scaled)
  // MPM variants
  MpmUpdate mpm_update = MpmUpdate::musl;
  // MPM defaults chosen in docs/mpm.md: GIMP (no cell-crossing noise) and the traction spread
  // over the last cell layer as eq. (48); linear hats and the end node fail on Fig. 10.
  MpmShape mpm_shape = MpmShape::gimp;
  // surface (force at the rod's end) | layers (eq. 48) | boundary_node
  MpmTraction mpm_traction = MpmTraction::surface;
  int mpm_traction_layers = 1;                // h of eq. (48)
  // Strain rate handed to the points: "reference" dv/dX (small strain, as section 3.1 and
  // [reference]); "current" dv/dx (eq. 61 literally, a logarithmic strain). docs/mpm.md.
  MpmStrain mpm_strain = MpmStrain::reference;
  // Skip the particles that have not left rest (ahead of the first wave): the same result up to
  // round-off (docs/mpm.md, "Particles at rest"); false: every particle in every step.
  bool mpm_skip_rest = true;
  double mpm_pic = 0.0;                       // PIC fraction of the particle velocity update
                                              // (0 = FLIP as eq. 57; 1 = PIC)
  // Artificial viscosity q = rho h (c_L C + c_Q h |eps_dot|) eps_dot added to the stress in
  // the MPM momentum balance (not in the material state); 0 = off. The quadratic term acts in
  // the shocks (|eps_dot| h of the order of the jump in strain) and hardly anywhere else: it
  // removes the overshoot at the top of a rate-dependent composite shock (Fig. 17) that c_E
  // and c_X do not reach, and with it c_L can be lower, which the slow fronts want
  // (docs/mpm.md, "Quadratic viscosity", round 2 session 9). These are the defaults of MUSL and
  // USF; USL has kUslViscosityLinear and no quadratic term (default_viscosity_linear(),
  // default_viscosity_quadratic(), applied by the loader as the hourglass control's default).
  static constexpr double kDefaultViscosityLinear = 0.07, kDefaultViscosityQuadratic = 8.0;
  static constexpr double kUslViscosityLinear = 0.1;
  double mpm_viscosity_linear = kDefaultViscosityLinear;        // c_L
  double mpm_viscosity_quadratic = kDefaultViscosityQuadratic;  // c_Q
  double mpm_viscosity_extrema = 0.5;         // c_E: extra linear viscosity next to a local extremum of the grid velocity (docs/mpm.md)
  double mpm_viscosity_martensite = 0.5;      // c_X: extra linear viscosity on the particles of martensite at rest (ringing; docs/mpm.md)
  // Fraction a of the intra-cell difference of the constitutive state removed per step: after
  // the update the particles of one reference cell move a of the way to their volume-weighted
  // mean state (0 = off; docs/mpm.md, "Cell-state mixing"). kDefaultCellMix with GIMP and MUSL
  // on an inelastic scene, 0 otherwise (default_cell_mix(), as the hourglass control's default;
  // session 9: with the hourglass control it removes the split of the two particles of a rate-
  // dependent shock's top cell, docs/mpm.md "Quadratic viscosity").
  static constexpr double kDefaultCellMix = 0.5;
  double mpm_cell_mix = kDefaultCellMix;
  // Hourglass control of the GIMP domains (MUSL): each inner domain corner moves by this
  // fraction of the shift that evens out the two particles' stresses beyond the local stress
  // gradient; 0 = off. docs/mpm.md, "Odd-even mode". Needs GIMP and MUSL: a case that does not
  // give it gets kDefaultHourglass with those on an inelastic scene and 0 otherwise
  // (default_hourglass(), applied by the loader).
  static constexpr double kDefaultHourglass = 0.35;
  double mpm_hourglass = kDefaultHourglass;
  // Threads of the MPM particle passes (P2G, G2P, the constitutive updates); the results are the
  // same for any number, bit for bit. 1 = none. docs/mpm.md, "Threads".
  int threads = 1;
  bool force_dt = false;                      // allow a step above the stable limit (studies)
  double dt = 0.0;                            // s; 0 = from CFL
  // MOL variants
  MolScheme mol_scheme = MolScheme::muscl;     // godunov (1st order) | muscl (2nd order)
  MolLimiter mol_limiter = MolLimiter::automatic;
  // Reference
  Backbone backbone = Backbone::driven;
  int reference_segments = 400;               // polygon segments of the front-tracking curve
  // MOL absolute tolerances per kind of unknown; 0 = atol times the scene's scale (stress: the
  // load in Pa; velocity: load / Z_A; strains: load / E_A).
  double mol_atol_stress = 0.0;               // Pa
  double mol_atol_velocity = 0.0;             // m/s
  double mol_atol_strain = 0.0;               // -
  int mol_order = 0;                          // method order (ARKODE tables); 0 = smawave default
  // Step budget of one MOL run (all segments); 0 = 20 (ssp, split, local) or 100 (erk, imex,
  // mri, bdf) times the CFL step count T / (rod.cfl dx / c_max), at least 5000 (docs/mol.md).
  long mol_max_steps = 0;
  // SSP table of mol_integrator = ssp | split | local; automatic ("auto"): ssprk33 for split on an
  // inelastic scene with mol_split_cfl > 0 (its step is limited while cells flow, so SSPRK(10,4)'s
  // larger step is of no use there), ssprk104 otherwise.
  MolSsp mol_ssp = MolSsp::automatic;
  // split: while cells flow, the step is at most mol_split_cfl dx / c_max (its relaxations must
  // come often: docs/mol.md, "split on flowing material"); 0 = the SSP step C_ssp rod.cfl dx / c_max.
  double mol_split_cfl = 0.1;
};

// The hourglass control's default for these settings: SolverOptions::kDefaultHourglass with GIMP
// and MUSL (which it needs) on a scene with an inelastic flow (the odd-even mode it removes comes
// from the particles' different inelastic histories), 0 otherwise.
inline double default_hourglass(const SolverOptions& o, const Physics& ph) noexcept {
  return o.mpm_shape == MpmShape::gimp && o.mpm_update == MpmUpdate::musl && !ph.elastic()
             ? SolverOptions::kDefaultHourglass
             : 0.0;
}
// The cell mixing's default for these settings: the scenes of the hourglass control's default.
inline double default_cell_mix(const SolverOptions& o, const Physics& ph) noexcept {
  return default_hourglass(o, ph) > 0.0 ? SolverOptions::kDefaultCellMix : 0.0;
}
// The artificial viscosity's defaults for these settings. USL takes its strain rate from the
// updated grid velocities, where a node the loaded end has just reached (little mass, the full
// force) gives the last particle a spike of strain rate: with the quadratic term, or with c_L
// below 0.1, the elastic rod under USL and GIMP ran away within 3 us (measured: NON_FINITE with
// c_Q = 2 or 8, a step shrinking to 6e-16 s with c_L = 0.07), so USL keeps round 1's c_L = 0.1
// and no quadratic term.
inline double default_viscosity_linear(const SolverOptions& o, const Physics& /*ph*/) noexcept {
  return o.mpm_update == MpmUpdate::usl ? SolverOptions::kUslViscosityLinear : SolverOptions::kDefaultViscosityLinear;
}
inline double default_viscosity_quadratic(const SolverOptions& o, const Physics& /*ph*/) noexcept {
  return o.mpm_update == MpmUpdate::usl ? 0.0 : SolverOptions::kDefaultViscosityQuadratic;
}

// The extra linear viscosity a particle can carry: the larger of c_E and c_X (the MPM kernel
// gives each particle one of them), what the stable step is bounded with.
inline double mpm_extra_viscosity(const SolverOptions& o) noexcept {
  return o.mpm_viscosity_extrema > o.mpm_viscosity_martensite ? o.mpm_viscosity_extrema : o.mpm_viscosity_martensite;
}

struct PointControl {
  PathControl control = PathControl::strain;  // what the path prescribes (point/driver.hpp)
  double strain_rate = 1000.0;     // 1/s (signed by strain_max for compression)
  double strain_max = 0.12;        // peak strain (negative: compression)
  double stress_max = 0.0;         // Pa, peak stress for stress control
  bool unload = false;             // unload back to zero stress after the peak
  int samples = 2000;              // output rows
};

struct OutputOptions {
  double end_time = 0.3e-3;                // s
  std::vector<double> profile_times;       // s
  std::vector<double> gauges;              // m
  int profile_points = 0;                  // samples per profile; 0 = one per cell
  double xt_interval = 0.0;                // s between x-t snapshots for front analysis; 0 = auto
  // Columns of the x-t field (xt.csv, front analysis); 0 = automatic (MPM, MOL: min(cells, 400);
  // reference: 200). N: N columns, at most one per cell (MOL) or particle (MPM).
  int xt_columns = 0;
  FieldFormat fields = FieldFormat::none;  // full fields (docs/outputs.md)
  double field_interval = 0.0;             // s between field snapshots; 0 = every step
  bool plots = true;                       // write PNG figures (needs python3-matplotlib)
};

// What a run may cost before it starts and while it runs (docs/reliability.md). The estimate of
// a run (io::estimate_cost) is checked against these before anything is allocated or solved;
// every stepping loop stops with a SolverError when it needs budget_factor times its estimate.
struct Limits {
  double memory_GiB = 4.0;       // stored fields and solver state
  double steps = 5e6;            // time steps of a rod run, integrator calls of a point path
  double cell_steps = 2e10;      // cells (or particles) x time steps
  double disk_GiB = 20.0;        // estimated size of the full fields (output.fields = "hdf5")
  double budget_factor = 20.0;   // a stepping loop fails past this many times its estimate
};

// What `smawave calibrate` fits when the command line does not say ([calibration]; the
// calibrate layer parses them, the case loader checks their form).
struct CalibrationSpec {
  std::string params;   // "KEY[:LO:HI],KEY..."
  std::string targets;  // "QUANTITY=VALUE[+-SIGMA]; ..."
};

struct Scene {
  std::string name;    // case-file stem
  std::string source;  // case-file path ("" when built in code)
  std::string title;   // the case file's title (for figures and reports; "" when it has none)
  MaterialParams material;
  Physics physics;
  RodGeometry rod;
  Loading loading;
  SolverOptions solver;
  PointControl point;
  OutputOptions output;
  Limits limits;
  CalibrationSpec calibration;
};

}  // namespace smawave
