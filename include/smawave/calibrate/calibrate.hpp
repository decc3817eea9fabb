#pragma once
// Which parameters make the waves (issue #19): sensitivities of every quantity a scene measures
// to case keys, and calibration of case keys to measured quantities. docs/calibration.md.
//
// Parameters are case keys (material.E_A_MPa, rod.density_kg_m3, ...) set through the case
// loader's --set mechanism, so names, units and checks are the schema's. Quantities (names as
// the command line and the CSVs spell them):
//   speed:KIND[#k]      m/s  speed of the k-th wave of that kind (k = 1 omitted) in the wave
//                            table: born at the loaded end or (reflected_*) at the fixed end
//   plateau:KIND[#k]    MPa  stress behind that wave
//   reflected_increment MPa  stress at the fixed end after the first reflection minus incident
//   arrival@X           ms   time at which the first wave's front (its half level) reaches the
//                            gauge at x = X m
//   char_speed:STAGE    m/s  sqrt(E_t / rho), E_t the backbone's tangent at the middle (in
//                            strain) of that stage: the characteristic speed of the stage
//   point_stress@EPS    MPa  stress of the point path (strain control at [point]
//                            strain_rate_per_s, in the sign of EPS) at strain EPS
// The fast model is the exact reference (run_reference) on the scene's backbone.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "smawave/core/result.hpp"
#include "smawave/io/case.hpp"
#include "smawave/reference/backbone.hpp"
#include "smawave/workflows/run.hpp"

namespace smawave::calibrate {

// Where scenes come from: a case file (or TOML text) plus --set overrides; every evaluation
// loads the case again with the parameters as extra overrides.
struct CaseSource {
  std::string path;                // case file; "" when text is given
  std::string text, name;          // TOML text and a name for it (tests)
  std::vector<std::string> sets;   // --set overrides applied first
  io::LoadedCase load(const std::vector<std::string>& extra = {}) const;
};

// One parameter: a numeric case key, its value in the key's unit, and its bounds.
// Spec "KEY" (bounds (0, inf), log transform; a key whose value is <= 0 is unbounded) or
// "KEY:LO:HI" (logistic transform between LO and HI).
struct Parameter {
  std::string key, unit;
  double value = 0.0;   // at the scene as loaded (key's unit)
  double lo = 0.0, hi = 0.0;
  bool bounded = false;  // LO:HI given
  bool positive = true;  // log transform when not bounded
};
// Parses "KEY[:LO:HI]" specs against the scene (InputError naming the spec for an unknown or
// non-numeric key, bad bounds or a value outside them).
std::vector<Parameter> parse_parameters(const std::vector<std::string>& specs, const io::LoadedCase& lc);
// The override "key=value" with the value written exactly.
std::string override_of(const std::string& key, double value);

struct Quantity {
  std::string name, unit;
  double value = 0.0;
};
using Quantities = std::vector<Quantity>;
const Quantity* find(const Quantities& q, const std::string& name);

struct QuantityOptions {
  std::vector<double> point_strains;  // point_stress@EPS quantities (empty: none)
  bool waves = true;                  // the reference's waves, reflection, arrivals
  bool trim = false;                  // end the reference just after the last load step
                                      // (no reflection or reflected waves then)
};
// The point strains of a scene when none are asked for: 1/4, 1/2 and 1 of [point] strain_max.
std::vector<double> default_point_strains(const Scene& s);
// Every quantity of the scene by the fast model: the exact reference on `dense` (the scene's
// backbone when null), char speeds of that backbone, point stresses by the scene's point
// integrator.
Quantities reference_quantities(const Scene& s, const QuantityOptions& o,
                                const reference::Curve* dense = nullptr);
// The wave quantities of a rod run (workflows::run: the measured wave table, reflection, gauges).
Quantities rod_quantities(const Scene& s, const workflows::RunOutput& run);

// Forward sensitivities of the point ODE by CVODES along a strain-controlled path from 0 to
// eps_max (> 0 tension, < 0 compression) at |rate|: sigma(eps) and d sigma / d p for each key
// (Pa per unit of the key), on `samples` equally spaced strains. Keys that the point ODE does
// not see (rod.*, loading.*, output.*) get zeros (`seen` false); any other key is not
// supported by CVODES (InputError). The jump of the sensitivities at transformation saturation
// (a discontinuous right-hand side) is applied at the root.
struct PointSensitivity {
  std::vector<double> eps, sigma;        // -, Pa
  std::vector<std::vector<double>> dsigma;  // [key][sample], Pa per key unit
  std::vector<bool> seen;
  // The stage boundaries the path crosses (transformation_onset, saturation, plastic_onset):
  // where, and how their strain and stress move with each key (total derivatives, per key unit).
  struct Event {
    std::string kind;
    double eps = 0.0, sigma = 0.0;
    std::vector<double> deps, dsigma;
  };
  std::vector<Event> events;
  long steps = 0, rhs_evals = 0;
};
PointSensitivity point_sensitivity(const Scene& s, const std::vector<std::string>& keys, double rate,
                                   double eps_max, int samples = 4000);
bool cvodes_supports(const std::string& key);
// Keys the point ODE reads (material.* numbers) or that leave it unchanged (rod, loading, output).
std::vector<std::string> cvodes_keys();

struct SensitivityOptions {
  std::vector<double> point_strains;  // empty: default_point_strains
  std::string rod = "";               // differences of rod runs: "mpm" | "mol" | "reference" |
                                      // "none"; "" = the scene's solver.rod
  double rel_step = 0.0;              // 0: cbrt(solver.rtol) in [1e-4, 0.05]
};
struct SensitivityRow {
  std::string quantity, unit, parameter, parameter_unit, method;
  double value = 0.0;       // quantity at the scene (by this method's base run)
  double derivative = 0.0;  // quantity unit per parameter unit
  double elasticity = 0.0;  // (p / q) dq/dp
};
struct SensitivityTable {
  std::vector<SensitivityRow> rows;
  std::vector<Parameter> params;
  double rel_step = 0.0;
  std::vector<std::string> notes;
};
SensitivityTable sensitivity(const CaseSource& src, const std::vector<std::string>& param_specs,
                             const SensitivityOptions& o);
double difference_step(const Scene& s);

struct Target {
  std::string quantity;
  double value = 0.0, sigma = 0.0;  // quantity's unit; sigma 0 = 0.1% of |value|
  bool sigma_given = false;
};
// "QUANTITY=VALUE[+-SIGMA]" (InputError naming the option for anything else).
Target parse_target(const std::string& spec, const std::string& where = "--target");

struct CalibrationOptions {
  std::string method = "lm";  // "lm" | "lmaccel" (geodesic acceleration; docs/calibration.md: why lm)
  int max_iterations = 100;
  double met_sigmas = 3.0;          // a target is met when |residual| <= this many sigmas
  std::vector<double> point_strains;  // extra point strains (the targets' are added)
  std::string check;                  // "" or a rod solver (mpm | mol) run at the fitted values
};
struct CheckRow {
  std::string quantity, unit;
  double target = 0.0, model = 0.0;  // the fast model's fitted value
  std::optional<double> rod;         // the rod solver's measured value (none: not measured)
};
struct FitParameter {
  Parameter p;
  double initial = 0.0, fitted = 0.0;
  std::optional<double> stderr_;  // key unit; empty when the data do not determine it
  bool at_bound = false;
};
struct ResidualRow {
  Target target;
  std::string unit;
  double initial = 0.0, fitted = 0.0;  // quantity at the start and at the optimum
  double normalised = 0.0;             // (fitted - target) / sigma
  bool met = false;
};
struct Fit {
  std::vector<FitParameter> params;
  std::vector<std::vector<double>> correlation;  // params x params (NaN-free; 0 where undetermined)
  std::vector<ResidualRow> residuals;
  double chi2_initial = 0.0, chi2 = 0.0;
  int iterations = 0, evaluations = 0, rejected = 0;
  std::string stop_reason;
  bool met = false;       // every target within met_sigmas
  std::string verdict;    // one sentence: fitted, or which target is left
  io::LoadedCase fitted;  // the case at the fitted values
  std::vector<std::string> fitted_overrides;
  std::string check_solver;        // "" when no rod check ran
  std::vector<CheckRow> check;
};
// What to fit: the command line's --params and --target, or else the case's [calibration] table
// (params "KEY[:LO:HI],...", targets "QUANTITY=VALUE[+-SIGMA]; ...").
struct Question {
  std::vector<std::string> params;
  std::vector<Target> targets;
};
Question calibration_question(const io::LoadedCase& lc, const std::vector<std::string>& param_specs,
                              const std::vector<std::string>& target_specs);

Fit calibrate(const CaseSource& src, const std::vector<std::string>& param_specs,
              const std::vector<Target>& targets, const CalibrationOptions& o);

// Output files (into a staged folder): sensitivity.csv (+ tornado_*.png); calibration.json,
// residuals.csv, fitted.toml, fit.png.
void write_sensitivity(const std::string& dir, const SensitivityTable& t, bool plots);
void write_calibration(const std::string& dir, const Fit& f, const CaseSource& src, bool plots);

}  // namespace smawave::calibrate
