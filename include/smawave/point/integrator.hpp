#pragma once
// Point integrators: advance one material point over an interval dt with a constant total
// strain rate. One small interface, implementations chosen by name from a registry.
//
// Contract of advance():
//  - y is the state at t, overwritten with the state at t + dt; on throw, y is unchanged.
//  - If the elastic trial stays inside both thresholds, no ODE solver is called
//    (stats().elastic_skips counts these).
//  - SUNDIALS memory is created once per integrator object and re-initialised per call;
//    nothing is allocated per call. `hint` (optional, per point) carries the next step size the
//    controller wanted (not the last step, which was cut to hit the stop time), to start from.
//  - A failure throws SolverError with the solver's own diagnosis.
// An integrator object is not thread-safe: use one per thread.
#include <array>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "smawave/material/model.hpp"

namespace smawave {

struct PointStats {
  long calls = 0;          // advance() calls
  long elastic_skips = 0;  // calls that never entered an ODE solver
  long steps = 0;          // internal steps
  long rhs_evals = 0;
  long jac_evals = 0;
  long nonlin_iters = 0;
  long lin_setups = 0;
  long error_test_fails = 0;
  long conv_fails = 0;
  long not_converged = 0;  // semi-implicit / return-map: iterations that did not converge
  long continued = 0;      // batched cvode-bdf solves that went on from the last call (order and steps kept)
  PointStats& operator+=(const PointStats& o) noexcept;
};

struct PointIntegratorOptions {
  double rtol = 1e-6;
  // Absolute tolerances per component (stress Pa, eps_tr, a Pa, eps_p, b Pa, R Pa).
  std::array<double, 6> atol = {1e-2, 1e-10, 1e-2, 1e-10, 1e-2, 1e-2};
  std::string butcher_table;  // arkode-dirk / arkode-erk: ARKODE table name; empty = default
  int order = 0;              // ARKODE method order (2..5) when no table is given; 0 = default
  double fixed_step = 0.0;    // s; > 0 forces a fixed internal step (fixed-step studies)
  int max_steps = 100000;     // per call
  int max_iters = 50;         // semi-implicit / return-map iteration limit
  int max_substeps = 4096;    // semi-implicit / return-map: sub-steps (step halvings) per call
  double iter_tol = 1e-10;    // semi-implicit eq. (46) err / return-map Newton tolerance
  bool rootfinding = true;    // locate flow switching and n = 1 instead of grinding through
  // arkode-dirk / arkode-erk / cvode-bdf: advance_batch() integrates the inelastic points of the
  // call whose flows do not switch within the step in a few SUNDIALS solves, one per group of
  // points with similar own steps (task-local Newton, worst-point error control, no
  // rootfinding); the others alone. false: advance_batch() calls advance() for each point. Off
  // by default: on the Fig. 10 rod (200 cells, rtol 1e-6) batched arkode-dirk's error is 16 %
  // above the per-point error, which the criterion does not allow (docs/perf/point.md).
  bool batch = false;
};

struct PointHint {
  double h_last = 0.0;  // step the controller wanted next at the end of the last call (s); 0: unknown
};

class PointIntegrator {
 public:
  virtual ~PointIntegrator() = default;
  virtual std::string_view name() const noexcept = 0;
  virtual void advance(State1D& y, double eps_dot, double dt, PointHint* hint = nullptr) = 0;
  // Advances the n points *y[i] at strain rates eps_dot[i] over the same dt. The default calls
  // advance(*y[i], eps_dot[i], dt, hint[i]) for each; the SUNDIALS integrators with
  // options.batch integrate the points that are not elastic in one solve, starting from
  // batch_hint (the batch's step; per-point hints are then not used). On throw the states that
  // were not yet written are unchanged (the batched solve writes none).
  virtual void advance_batch(State1D* const* y, const double* eps_dot, PointHint* const* hint,
                             std::size_t n, double dt, PointHint* batch_hint);
  // Algorithmic tangent d sigma(t+dt) / d eps(t+dt) of the last advance() (Pa); return-map gives
  // the consistent tangent, others may return E(n) or a finite-difference estimate.
  virtual double tangent() const noexcept = 0;
  // The elastic trial that advance() and advance_batch() begin with, alone: true when the step
  // is elastic (y advanced; counted as a call and an elastic skip), else y and the counts are
  // untouched. A batching caller (the MPM rod) keeps elastic points out of its queue with it.
  bool elastic_call(State1D& y, double eps_dot, double dt) noexcept {
    double E = 0.0;
    if (!model_.elastic_step(y, eps_dot, dt, E)) return false;
    ++stats_.calls;
    ++stats_.elastic_skips;
    return true;
  }
  const PointStats& stats() const noexcept { return stats_; }
  void reset_stats() noexcept { stats_ = {}; }
  const Model1D& model() const noexcept { return model_; }

 protected:
  explicit PointIntegrator(const Model1D& model) : model_(model) {}
  const Model1D& model_;  // outlives the integrator
  PointStats stats_;
};

// The registry of point integrators: one entry per integrator, with its name (what
// solver.point_integrator spells), its traits and its factory. The schema's choices, --help,
// `smawave keys`, the studies and the tests read this table; adding an integrator is one entry
// here, its enum value and its file (docs/architecture.md).
enum class PointMethod { arkode_dirk, arkode_erk, cvode_bdf, semi_implicit, return_map };
enum class SundialsPackage { none, arkode, cvode };
enum class ButcherFamily { none, dirk, erk };  // which ARKODE tables solver.butcher_table takes

struct PointTraits {
  bool adaptive = false;    // error-controlled step size (rtol, atol)
  bool implicit = false;    // solves a nonlinear system per step (Newton)
  // Fixed sub-steps iterated to solver.iter_tol (step halvings on failure): the studies sweep
  // its step and iter_tol instead of rtol.
  bool fixed_step = false;
  SundialsPackage package = SundialsPackage::none;
  bool batchable = false;   // advance_batch() integrates many points in one solve (point_batch)
  ButcherFamily tables = ButcherFamily::none;
};

struct PointIntegratorEntry {
  PointMethod id;
  std::string_view name;
  PointTraits traits;
  std::unique_ptr<PointIntegrator> (*make)(const Model1D&, const PointIntegratorOptions&);
};
std::span<const PointIntegratorEntry> point_integrators();
const PointIntegratorEntry& point_integrator_entry(PointMethod id);
std::string name_of(PointMethod id);
inline std::span<const PointIntegratorEntry> registry_of(PointMethod) { return point_integrators(); }

std::unique_ptr<PointIntegrator> make_point_integrator(PointMethod id, const Model1D& model,
                                                       const PointIntegratorOptions& opts);
// By name; throws InputError (key "solver.point_integrator", with the nearest name) for unknown names.
std::unique_ptr<PointIntegrator> make_point_integrator(std::string_view name, const Model1D& model,
                                                       const PointIntegratorOptions& opts);
// The registry's names, in table order.
const std::vector<std::string>& point_integrator_names();

// ARKODE's Butcher table names (SUNDIALS 6.4): implicit (DIRK, for arkode-dirk) or explicit
// (ERK, arkode-erk), checked at load against the integrator's ButcherFamily.
struct ButcherTableEntry {
  std::string_view name;
  ButcherFamily family;
};
std::span<const ButcherTableEntry> arkode_tables();
const std::vector<std::string>& arkode_table_names(bool implicit);

}  // namespace smawave
