#pragma once
// Batched SUNDIALS integration of many material points over one rod step (private to the point
// layer; used by the SUNDIALS integrators' advance_batch when PointIntegratorOptions::batch).
//
// One SUNDIALS solve for all inelastic points of a call: the state vector holds the points
// block after block (6 components each); the nonlinear solver is task-local Newton (each 6x6
// block iterates, tests its own convergence and stops, with the analytic Jacobian factored per
// block and reused across stages and steps of the call while its gamma stays within 20 %); the
// error norm is the worst block's WRMS norm (a max over blocks, so one point's error is never
// diluted by the number of points). No rootfinding: the error control resolves the kinks.
#include <cstddef>
#include <memory>
#include <string>

#include "smawave/point/integrator.hpp"

namespace smawave::detail {

enum class BatchKind { dirk, erk, bdf };

class BatchEngine {
 public:
  virtual ~BatchEngine() = default;
  // Integrates the m points y[i] (inelastic at the start: the elastic trial has been done) with
  // strain rates eps_dot[i] over dt. h_hint: in, the initial step (0: SUNDIALS' estimate); out,
  // the step the controller wants next. Stats are added to `stats` per point (steps = point
  // steps). h_point (size m): out, each point's own next step estimated from its block's worst
  // error test of the call (ARKODE: h_mean 0.9 err_b^(-1/3) within [0.1, 10] h_mean, h_mean = dt
  // over the call's steps; not after an initial step of 0); CVODE and fixed
  // steps: the batch's next step. Throws SolverError (states unchanged) on failure.
  virtual void solve(State1D* const* y, const double* eps_dot, std::size_t m, double dt,
                     double& h_hint, double* h_point, PointStats& stats) = 0;
  // True when solve() of these m points would go on from the last call (cvode-bdf: the same
  // points, unchanged since), keeping CVODE's order and step history.
  virtual bool continues(State1D* const* y, std::size_t m) const = 0;
};

std::unique_ptr<BatchEngine> make_batch_engine(BatchKind kind, std::string name, const Model1D& m,
                                               const PointIntegratorOptions& o);

}  // namespace smawave::detail
