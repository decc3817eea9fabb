#pragma once
// Shared pieces of the point integrators (private to the point layer).
#include <cmath>
#include <memory>
#include <string>

#include "smawave/core/error.hpp"
#include "smawave/point/integrator.hpp"

namespace smawave::detail {

// Start of every advance(): counts the call and runs the elastic trial (Model1D::elastic_step).
// True when y was advanced exactly (counted in elastic_skips) and no solver needs to be called.
inline bool elastic_trial(const Model1D& m, PointStats& stats, State1D& y, double eps_dot,
                          double dt, double& tangent) noexcept {
  ++stats.calls;
  if (!m.elastic_step(y, eps_dot, dt, tangent)) return false;
  ++stats.elastic_skips;
  return true;
}

inline bool finite(const State1D& y) noexcept {
  for (double v : y.pack())
    if (!std::isfinite(v)) return false;
  return true;
}

inline void require_finite(const State1D& y, std::string_view solver, double t) {
  if (!finite(y))
    throw SolverError(std::string(solver), "advance", 0, "NON_FINITE_STATE", t,
                      "the integrated state is not finite");
}

// Snap |eps_tr| onto eps_m when it reached saturation within rounding, so that the n = 1
// blocking rule (|eps_tr| >= eps_m) holds after a restart at that root.
inline void snap_saturation(const Model1D& m, State1D& y) noexcept {
  const double em = m.params().eps_m;
  if (std::abs(std::abs(y.eps_tr) - em) <= 1e-9 * em) y.eps_tr = std::copysign(em, y.eps_tr);
}

std::unique_ptr<PointIntegrator> make_arkode_dirk(const Model1D&, const PointIntegratorOptions&);
std::unique_ptr<PointIntegrator> make_arkode_erk(const Model1D&, const PointIntegratorOptions&);
std::unique_ptr<PointIntegrator> make_cvode_bdf(const Model1D&, const PointIntegratorOptions&);
std::unique_ptr<PointIntegrator> make_semi_implicit(const Model1D&, const PointIntegratorOptions&);
std::unique_ptr<PointIntegrator> make_return_map(const Model1D&, const PointIntegratorOptions&);

}  // namespace smawave::detail
