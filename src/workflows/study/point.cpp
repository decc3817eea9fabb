// The point level of the studies: a strain path at one material point driven by advance()
// calls of a macro step, timed in thread CPU, and its converged reference.
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "smawave/analysis/metrics.hpp"
#include "smawave/core/clock.hpp"
#include "smawave/core/error.hpp"
#include "smawave/material/model.hpp"
#include "internal.hpp"

namespace smawave::workflows::study {

PointProblem point_problem(const Scene& s, double strain_max_override) {
  if (s.point.control != PathControl::strain)
    throw InputError(s.source, "point.control", name_of(s.point.control), "the study drives strain-controlled paths only");
  PointProblem p;
  p.name = s.name;
  p.material = s.material;
  p.physics = s.physics;
  const double peak = strain_max_override > 0.0 ? std::copysign(strain_max_override, s.point.strain_max)
                                                 : s.point.strain_max;
  if (peak == 0.0 || s.point.strain_rate == 0.0)
    throw InputError(s.source, "point.strain_max", num(peak), "the study needs a nonzero peak strain and rate");
  p.eps_dot = std::copysign(std::abs(s.point.strain_rate), peak);
  p.t_end = std::abs(peak / s.point.strain_rate);
  return p;
}

PointIntegratorOptions point_options(const PointIntegratorOptions& base, double rtol) {
  PointIntegratorOptions o = base;
  const PointIntegratorOptions defaults;
  o.rtol = rtol;
  for (std::size_t i = 0; i < o.atol.size(); ++i) o.atol[i] = defaults.atol[i] * rtol / defaults.rtol;
  return o;
}


namespace {

// One macro step of the run: the one point by advance(), or the points of a batch by advance_batch().
struct Points {
  std::vector<State1D> y;
  std::vector<PointHint> hint;
  std::vector<State1D*> yp;
  std::vector<PointHint*> hp;
  PointHint batch_hint;
  explicit Points(std::size_t n) : y(n), hint(n) {
    for (std::size_t k = 0; k < n; ++k) {
      yp.push_back(&y[k]);
      hp.push_back(&hint[k]);
    }
  }
};

}  // namespace

std::vector<double> batch_rates(const PointProblem& p, int n) {
  std::vector<double> r;
  for (int k = 0; k < n; ++k) r.push_back(p.eps_dot * (0.8 + 0.4 * k / std::max(1, n - 1)));
  return r;
}

PointProblem at_rate(const PointProblem& p, double eps_dot) {
  PointProblem q = p;
  q.eps_dot = eps_dot;
  return q;
}

PathOut drive_path(const PointProblem& p, const std::string& method, const PointIntegratorOptions& o, double dt,
                   int repeats, long step_budget, const std::vector<double>& rates) {
  PathOut out;
  out.dt = dt;
  out.points = rates.empty() ? 1 : static_cast<int>(rates.size());
  const auto np = static_cast<std::size_t>(out.points);
  const long n = static_cast<long>(std::floor(p.t_end / dt + 1e-9));
  const auto ns = static_cast<std::size_t>(std::max(0L, n));
  double t = 0.0;
  try {
    if (n < 1) throw InputError("", "study.dt", num(dt), "the step is longer than the path");
    const Model1D model(p.material, p.physics);
    auto integ = make_point_integrator(method, model, o);
    out.cpu_best = std::numeric_limits<double>::infinity();
    for (int r = 0; r < std::max(1, repeats); ++r) {
      integ->reset_stats();
      out.stress.assign(ns * np, 0.0);
      Points pts(np);
      const double c0 = thread_cpu_seconds();
      for (long i = 0; i < n; ++i) {
        t = static_cast<double>(i) * dt;
        if (rates.empty())
          integ->advance(pts.y[0], p.eps_dot, dt, &pts.hint[0]);
        else
          integ->advance_batch(pts.yp.data(), rates.data(), pts.hp.data(), np, dt, &pts.batch_hint);
        for (std::size_t k = 0; k < np; ++k) {
          const State1D& y = pts.y[k];
          if (!std::isfinite(y.stress) || !std::isfinite(y.eps_tr) || !std::isfinite(y.eps_p))
            throw SolverError(method, "advance", 0, "NON_FINITE", t + dt,
                              "first non-finite state value at strain " +
                                  num((rates.empty() ? p.eps_dot : rates[k]) * (t + dt)));
          out.stress[k * ns + static_cast<std::size_t>(i)] = y.stress;
        }
        if (step_budget > 0 && integ->stats().steps > step_budget)
          throw SolverError(method, "study", 0, "STUDY_STEP_BUDGET", t + dt,
                            fmt::format("more than {} internal steps along the path (stiffness-limited)", step_budget));
      }
      out.cpu_best = std::min(out.cpu_best, thread_cpu_seconds() - c0);
    }
    out.stats = integ->stats();
  } catch (...) {
    out.failed = true;
    out.message = failure_message(std::current_exception());
    out.stress.clear();
  }
  return out;
}

// max_i |sigma_i - sigma_ref(t_i)| / max |sigma_ref|, the reference linearly interpolated
// (exact when dt is a multiple of the reference's step).
double path_error(const PathOut& run, const PathOut& ref) {
  if (run.failed || ref.failed) return kNaN;
  return analysis::path_error(run.stress, run.dt, ref.stress, ref.dt);
}

// The worst point of a multi-point run against each point's own reference.
double path_error(const PathOut& run, const std::vector<PathOut>& refs) {
  if (run.failed || refs.size() != static_cast<std::size_t>(run.points)) return kNaN;
  const std::size_t ns = run.stress.size() / refs.size();
  double worst = 0.0;
  for (std::size_t k = 0; k < refs.size(); ++k) {
    if (refs[k].failed) return kNaN;
    const auto first = run.stress.begin() + static_cast<std::ptrdiff_t>(k * ns);
    const std::vector<double> one(first, first + static_cast<std::ptrdiff_t>(ns));
    worst = std::max(worst, analysis::path_error(one, run.dt, refs[k].stress, refs[k].dt));
  }
  return worst;
}

// A tightly converged path: the first of a chain of tight settings that succeeds (ARKODE's DIRK
// first: at rtol 1e-12 CVODE's BDF stays ~5e-9 away from the two ARKODE methods, which agree to
// ~1e-11), checked against the explicit ERK where that succeeds too.
PathOut converged_path(const PointProblem& p, double dt_ref, double rtol, std::string& what) {
  const std::vector<std::pair<std::string, double>> chain = {
      {"arkode-dirk", rtol}, {"cvode-bdf", rtol}, {"arkode-dirk", rtol * 100.0}, {"cvode-bdf", rtol * 100.0}};
  PathOut out;
  std::string failures;
  for (const auto& [m, tol] : chain) {
    out = drive_path(p, m, point_options({}, tol), dt_ref, 1, 0);
    if (!out.failed) {
      what = fmt::format("{} rtol={:g} dt={:g}us", m, tol, dt_ref * 1e6);
      const PathOut check = drive_path(p, "arkode-erk", point_options({}, tol), dt_ref, 1, 20000000);
      if (!check.failed) what += fmt::format(" (arkode-erk agrees to {:.1e})", path_error(check, out));
      return out;
    }
    failures += (failures.empty() ? "" : "; ") + m + ": " + out.message;
  }
  what = "no converged reference (" + failures + ")";
  return out;
}

double failures_of(const PointStats& s) {
  return static_cast<double>(s.error_test_fails + s.conv_fails + s.not_converged);
}

}  // namespace smawave::workflows::study
