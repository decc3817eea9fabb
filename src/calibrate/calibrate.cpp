// smawave calibrate: weighted nonlinear least squares over case keys with GSL's
// gsl_multifit_nlinear (trust region: Levenberg-Marquardt by default; geodesic acceleration
// on request), the exact reference as the model (docs/calibration.md).
//
//   minimise  sum_i ((q_i(p) - t_i) / sigma_i)^2   over the chosen keys p
// Bounds by transforms: p = lo + (hi - lo) / (1 + exp(-u)) between given bounds; p = p0 exp(u)
// for a positive key without bounds; p = p0 + max(|p0|, 1) u otherwise. The Jacobian in u is
// a central difference (step 1e-3 in u: 0.1% of a positive key); covariance
// (J^T J)^-1 at the optimum (gsl_multifit_nlinear_covar; the residuals are already divided by
// sigma), mapped back by dp/du. A trial point the schema refuses or a solver cannot do returns
// large residuals, so the trust region rejects the step instead of failing.
#include <gsl/gsl_blas.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_matrix.h>
#include <gsl/gsl_multifit_nlinear.h>
#include <gsl/gsl_vector.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <fstream>
#include <memory>
#include <utility>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "detail.hpp"
#include "smawave/config/case.hpp"
#include "smawave/calibrate/calibrate.hpp"
#include "smawave/core/error.hpp"
#include "smawave/core/text.hpp"
#include "smawave/io/output.hpp"
#include "smawave/rod/run.hpp"
#include "smawave/workflows/run.hpp"
#include "smawave/sundials/callback.hpp"

namespace smawave::calibrate {

namespace {

constexpr double kPenalty = 1e6;  // residual of a trial point that cannot be evaluated
constexpr double kJacobianStep = 1e-3;

struct Problem {
  const CaseSource* src = nullptr;
  std::vector<Parameter> params;
  std::vector<Target> targets;
  QuantityOptions qo;
  sundials::CallbackGuard guard;  // an unexpected exception inside a GSL callback (rethrown after GSL returns)
  int evaluations = 0, rejected = 0;

  double to_p(std::size_t j, double u) const {
    const Parameter& p = params[j];
    if (p.bounded) return p.lo + (p.hi - p.lo) / (1.0 + std::exp(-u));
    if (p.positive) return p.value * std::exp(u);
    return p.value + std::max(std::abs(p.value), 1.0) * u;
  }
  double dp_du(std::size_t j, double u) const {
    const Parameter& p = params[j];
    if (p.bounded) {
      const double v = to_p(j, u);
      return (v - p.lo) * (p.hi - v) / (p.hi - p.lo);
    }
    if (p.positive) return to_p(j, u);
    return std::max(std::abs(p.value), 1.0);
  }
  double u_of(std::size_t j) const {
    const Parameter& p = params[j];
    if (p.bounded) return std::log((p.value - p.lo) / (p.hi - p.value));
    return 0.0;
  }
  std::vector<std::string> overrides(const std::vector<double>& pv) const {
    std::vector<std::string> o;
    for (std::size_t j = 0; j < params.size(); ++j) o.push_back(override_of(params[j].key, pv[j]));
    return o;
  }
  // The target quantities at p (InputError / SolverError when the scene cannot be run there).
  Quantities model(const std::vector<double>& pv) const {
    const io::LoadedCase lc = src->load(overrides(pv));
    return reference_quantities(lc.scene, qo);
  }
  std::vector<double> p_of(const gsl_vector* u) const {
    std::vector<double> pv(params.size());
    for (std::size_t j = 0; j < params.size(); ++j) pv[j] = to_p(j, gsl_vector_get(u, j));
    return pv;
  }
  // Residuals at u; false (and penalty residuals) when the point cannot be evaluated.
  bool residuals(const gsl_vector* u, gsl_vector* r) {
    ++evaluations;
    try {
      const Quantities q = model(p_of(u));
      bool all = true;
      for (std::size_t i = 0; i < targets.size(); ++i) {
        const Quantity* x = find(q, targets[i].quantity);
        all = all && x;
        gsl_vector_set(r, i, x ? (x->value - targets[i].value) / targets[i].sigma : kPenalty);
      }
      if (!all) ++rejected;
      return all;
    } catch (const InputError&) {
    } catch (const SolverError&) {
    }
    ++rejected;
    gsl_vector_set_all(r, kPenalty);
    return false;
  }
};

int f_cb(const gsl_vector* u, void* data, gsl_vector* r) {
  auto* pr = static_cast<Problem*>(data);
  return pr->guard([&] {
    pr->residuals(u, r);
    return GSL_SUCCESS;
  }, GSL_EBADFUNC);
}

int df_cb(const gsl_vector* u, void* data, gsl_matrix* J) {
  auto* pr = static_cast<Problem*>(data);
  return pr->guard([&] {
    const std::size_t n = J->size1, m = J->size2;
    std::unique_ptr<gsl_vector, void (*)(gsl_vector*)> up(gsl_vector_alloc(m), gsl_vector_free),
        rp(gsl_vector_alloc(n), gsl_vector_free), rm(gsl_vector_alloc(n), gsl_vector_free),
        r0(gsl_vector_alloc(n), gsl_vector_free);
    bool have0 = false;
    for (std::size_t j = 0; j < m; ++j) {
      gsl_vector_memcpy(up.get(), u);
      const double uj = gsl_vector_get(u, j);
      gsl_vector_set(up.get(), j, uj + kJacobianStep);
      const bool okp = pr->residuals(up.get(), rp.get());
      gsl_vector_set(up.get(), j, uj - kJacobianStep);
      const bool okm = pr->residuals(up.get(), rm.get());
      double h = 2.0 * kJacobianStep;
      if (okp != okm) {  // one-sided at a point the scene refuses on one side
        if (!have0) have0 = pr->residuals(u, r0.get());
        if (okp) gsl_vector_memcpy(rm.get(), r0.get());
        else gsl_vector_memcpy(rp.get(), r0.get());
        h = kJacobianStep;
      }
      for (std::size_t i = 0; i < n; ++i)
        gsl_matrix_set(J, i, j, okp || okm ? (gsl_vector_get(rp.get(), i) - gsl_vector_get(rm.get(), i)) / h : 0.0);
    }
    return GSL_SUCCESS;
  }, GSL_EBADFUNC);
}

bool needs_reflection(const std::string& q) {
  return q == "reflected_increment" || q.find(":reflected_") != std::string::npos;
}

std::string fmt_value(double v) { return fmt::format("{:.6g}", v); }

}  // namespace

namespace {

using GslVector = std::unique_ptr<gsl_vector, void (*)(gsl_vector*)>;
using GslMatrix = std::unique_ptr<gsl_matrix, void (*)(gsl_matrix*)>;

void check_options(const std::vector<Target>& targets, const CalibrationOptions& o) {
  if (targets.empty()) throw InputError("--target", "--target", "", "give at least one target QUANTITY=VALUE[+-SIGMA]");
  if (!o.check.empty() && o.check != "mpm" && o.check != "mol")
    throw InputError("--check", "--check", o.check, "expected mpm or mol");
  if (o.method != "lm" && o.method != "lmaccel")
    throw InputError("--method", "--method", o.method, "expected lm or lmaccel");
}

// What the model has to compute for the targets (point strains, waves, the untrimmed run for a
// reflection); a target given twice is refused.
void quantity_options(const std::vector<Target>& targets, QuantityOptions& qo) {
  for (const auto& t : targets) {
    if (t.quantity.rfind("point_stress@", 0) == 0) {
      double e = 0.0;
      try {
        e = std::stod(t.quantity.substr(13));
      } catch (const std::exception&) {
        throw InputError("--target", t.quantity, fmt_value(t.value), "expected point_stress@STRAIN with a number");
      }
      if (std::find(qo.point_strains.begin(), qo.point_strains.end(), e) == qo.point_strains.end())
        qo.point_strains.push_back(e);
    } else {
      qo.waves = true;
    }
    if (needs_reflection(t.quantity)) qo.trim = false;
  }
  for (std::size_t i = 0; i < targets.size(); ++i)
    for (std::size_t k = 0; k < i; ++k)
      if (targets[i].quantity == targets[k].quantity)
        throw InputError("--target", targets[i].quantity, fmt_value(targets[i].value), "given twice");
}

// Every target must be a quantity the scene produces at its own values (q0).
void require_produced(const std::vector<Target>& targets, const Quantities& q0) {
  for (const auto& t : targets)
    if (!find(q0, t.quantity)) {
      std::string have;
      for (const auto& q : q0) have += (have.empty() ? "" : ", ") + q.name;
      throw InputError("--target", t.quantity, fmt_value(t.value),
                       "the scene does not produce this quantity at its values; it produces: " + have);
    }
}

// GSL's trust-region least squares from the scene's values; returns the position (unbounded
// parameters u) at the end, with fit.chi2_initial, iterations and stop_reason set.
GslVector solve(Problem& pr, const CalibrationOptions& o, Fit& fit) {
  const std::size_t n = pr.targets.size(), m = pr.params.size();
  gsl_multifit_nlinear_fdf fdf;
  fdf.f = f_cb;
  fdf.df = df_cb;
  fdf.fvv = nullptr;  // geodesic acceleration: GSL's finite-difference second directional derivative
  fdf.n = n;
  fdf.p = m;
  fdf.params = &pr;
  gsl_multifit_nlinear_parameters fp = gsl_multifit_nlinear_default_parameters();
  fp.trs = o.method == "lmaccel" ? gsl_multifit_nlinear_trs_lmaccel : gsl_multifit_nlinear_trs_lm;
  fp.scale = gsl_multifit_nlinear_scale_more;
  fp.solver = gsl_multifit_nlinear_solver_qr;  // robust for a rank-deficient J (a key with no effect)
  gsl_set_error_handler_off();
  std::unique_ptr<gsl_multifit_nlinear_workspace, void (*)(gsl_multifit_nlinear_workspace*)> w(
      gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &fp, n, m), gsl_multifit_nlinear_free);
  if (!w) throw SolverError("gsl", "gsl_multifit_nlinear_alloc", GSL_ENOMEM, "GSL_ENOMEM", 0.0);
  GslVector u0(gsl_vector_alloc(m), gsl_vector_free);
  for (std::size_t j = 0; j < m; ++j) gsl_vector_set(u0.get(), j, pr.u_of(j));
  int status = gsl_multifit_nlinear_init(u0.get(), &fdf, w.get());
  pr.guard.rethrow_if_any();
  if (status != GSL_SUCCESS)
    throw SolverError("gsl", "gsl_multifit_nlinear_init", status, gsl_strerror(status), 0.0);
  {
    const gsl_vector* r = gsl_multifit_nlinear_residual(w.get());
    gsl_blas_ddot(r, r, &fit.chi2_initial);
  }
  int info = 0;
  status = gsl_multifit_nlinear_driver(static_cast<std::size_t>(o.max_iterations), 1e-10, 1e-12, 1e-14, nullptr,
                                       nullptr, &info, w.get());
  pr.guard.rethrow_if_any();
  fit.iterations = static_cast<int>(gsl_multifit_nlinear_niter(w.get()));
  if (status == GSL_SUCCESS) fit.stop_reason = info == 1 ? "small step (xtol)" : info == 2 ? "small gradient (gtol)" : "converged";
  else if (status == GSL_EMAXITER) fit.stop_reason = fmt::format("iteration limit ({})", o.max_iterations);
  else if (status == GSL_ENOPROG) fit.stop_reason = "no further decrease possible (GSL_ENOPROG): the optimum found";
  else throw SolverError("gsl", "gsl_multifit_nlinear_driver", status, gsl_strerror(status), 0.0);
  GslVector u(gsl_vector_alloc(m), gsl_vector_free);
  gsl_vector_memcpy(u.get(), gsl_multifit_nlinear_position(w.get()));
  return u;
}

// At the optimum u: chi2, the parameters with their standard errors (from the covariance of
// the Jacobian there; the workspace's J may be from the last trial) and their correlations.
void at_optimum(Problem& pr, const gsl_vector* u, const std::vector<double>& pv, Fit& fit) {
  const std::size_t n = pr.targets.size(), m = pr.params.size();
  GslVector r(gsl_vector_alloc(n), gsl_vector_free);
  GslMatrix J(gsl_matrix_alloc(n, m), gsl_matrix_free), cov(gsl_matrix_alloc(m, m), gsl_matrix_free);
  const bool ok = pr.residuals(u, r.get());
  pr.guard.rethrow_if_any();
  if (!ok) throw SolverError("gsl", "gsl_multifit_nlinear_driver", GSL_EFAILED, "GSL_EFAILED", 0.0,
                             "the fit ended at a point the scene cannot be evaluated at");
  df_cb(u, &pr, J.get());
  pr.guard.rethrow_if_any();
  gsl_multifit_nlinear_covar(J.get(), 1e-10, cov.get());
  gsl_blas_ddot(r.get(), r.get(), &fit.chi2);
  fit.evaluations = pr.evaluations;
  fit.rejected = pr.rejected;
  for (std::size_t j = 0; j < m; ++j) {
    FitParameter f;
    f.p = pr.params[j];
    f.initial = pr.params[j].value;
    f.fitted = pv[j];
    const double c = gsl_matrix_get(cov.get(), j, j);
    if (c > 0.0 && std::isfinite(c)) f.stderr_ = std::abs(pr.dp_du(j, gsl_vector_get(u, j))) * std::sqrt(c);
    if (f.p.bounded) f.at_bound = std::abs(gsl_vector_get(u, j)) > 15.0;  // within 3e-7 of a bound
    fit.params.push_back(f);
  }
  fit.correlation.assign(m, std::vector<double>(m, 0.0));
  for (std::size_t i = 0; i < m; ++i)
    for (std::size_t j = 0; j < m; ++j) {
      const double a = gsl_matrix_get(cov.get(), i, i), b = gsl_matrix_get(cov.get(), j, j);
      if (a > 0.0 && b > 0.0) fit.correlation[i][j] = gsl_matrix_get(cov.get(), i, j) / std::sqrt(a * b);
    }
}

// The residual table (initial q0, fitted qf) and the verdict.
void residuals_and_verdict(const std::vector<Target>& targets, const Quantities& q0, const Quantities& qf,
                           const CalibrationOptions& o, Fit& fit) {
  const std::size_t n = targets.size(), m = fit.params.size();
  fit.met = true;
  const ResidualRow* worst = nullptr;
  for (std::size_t i = 0; i < n; ++i) {
    ResidualRow row;
    row.target = targets[i];
    row.unit = find(q0, targets[i].quantity)->unit;
    row.initial = find(q0, targets[i].quantity)->value;
    row.fitted = find(qf, targets[i].quantity)->value;
    row.normalised = (row.fitted - row.target.value) / row.target.sigma;
    row.met = std::abs(row.normalised) <= o.met_sigmas;
    fit.met = fit.met && row.met;
    fit.residuals.push_back(row);
  }
  for (const auto& row : fit.residuals)
    if (!worst || std::abs(row.normalised) > std::abs(worst->normalised)) worst = &row;
  std::string bounds;
  for (const auto& f : fit.params)
    if (f.at_bound) bounds += fmt::format("; {} ended at a bound ({})", f.p.key, fmt_value(f.fitted));
  if (fit.met) {
    fit.verdict = fmt::format("fitted: every target within {} sigma (chi2 = {:.4g} over {} targets, {} parameters){}",
                              o.met_sigmas, fit.chi2, n, m, bounds);
    return;
  }
  std::string left;
  for (const auto& row : fit.residuals)
    if (!row.met)
      left += fmt::format("{}{} = {} {} against {} +- {} ({:+.3g} sigma)", left.empty() ? "" : "; ", row.target.quantity,
                          fmt_value(row.fitted), row.unit, fmt_value(row.target.value), fmt_value(row.target.sigma),
                          row.normalised);
  std::string keys;
  for (const auto& f : fit.params) keys += (keys.empty() ? "" : ", ") + f.p.key;
  fit.verdict = fmt::format("the targets cannot be met by {}: at the optimum chi2 = {:.4g}, the largest residual "
                            "{} ({:+.3g} sigma); left: {}{}",
                            keys, fit.chi2, worst->target.quantity, worst->normalised, left, bounds);
}

// The final check: a full rod run at the fitted values, its measured quantities beside the model's.
void rod_check(const CalibrationOptions& o, Fit& fit) {
  const Scene s = config::edit_scene(
      fit.fitted.scene, [&](Scene& e) { e.solver.rod = id_of(rod_solvers(), o.check, "--check"); }, "--check");
  const Quantities qr = rod_quantities(s, workflows::run(s));
  fit.check_solver = o.check;
  for (const auto& row : fit.residuals) {
    CheckRow c{row.target.quantity, row.unit, row.target.value, row.fitted, std::nullopt};
    if (const Quantity* x = find(qr, row.target.quantity)) c.rod = x->value;
    fit.check.push_back(c);
  }
}

}  // namespace

Fit calibrate(const CaseSource& src, const std::vector<std::string>& specs, const std::vector<Target>& targets,
              const CalibrationOptions& o) {
  check_options(targets, o);
  const io::LoadedCase lc0 = src.load();
  Problem pr;
  pr.src = &src;
  pr.params = parse_parameters(specs, lc0);
  pr.targets = targets;
  pr.qo.point_strains = o.point_strains;
  pr.qo.waves = false;
  pr.qo.trim = true;
  quantity_options(targets, pr.qo);
  std::vector<double> p0;
  for (const auto& p : pr.params) p0.push_back(p.value);
  const Quantities q0 = pr.model(p0);
  require_produced(targets, q0);

  Fit fit;
  const GslVector u = solve(pr, o, fit);
  const std::vector<double> pv = pr.p_of(u.get());
  at_optimum(pr, u.get(), pv, fit);
  const Quantities qf = pr.model(pv);
  residuals_and_verdict(targets, q0, qf, o, fit);
  for (const auto& f : fit.params) fit.fitted_overrides.push_back(override_of(f.p.key, f.fitted));
  fit.fitted = src.load(fit.fitted_overrides);
  if (!o.check.empty()) rod_check(o, fit);
  return fit;
}

void write_calibration(const std::string& dir, const Fit& f, const CaseSource& src, bool plots) {
  const std::filesystem::path d(dir);
  nlohmann::json params = nlohmann::json::array();
  for (const auto& p : f.params) {
    nlohmann::json j{{"key", p.p.key},       {"unit", p.p.unit},   {"initial", p.initial},
                     {"fitted", p.fitted},   {"at_bound", p.at_bound}};
    j["stderr"] = p.stderr_ ? nlohmann::json(*p.stderr_) : nlohmann::json(nullptr);
    j["bounds"] = p.p.bounded ? nlohmann::json{p.p.lo, p.p.hi} : nlohmann::json(nullptr);
    j["transform"] = p.p.bounded ? "logistic" : p.p.positive ? "log" : "linear";
    params.push_back(j);
  }
  nlohmann::json res = nlohmann::json::array();
  auto csv = io::open_out(d / "residuals.csv");
  csv << "quantity,unit,target,sigma,sigma_given,initial,fitted,normalised_residual,met\n";
  for (const auto& r : f.residuals) {
    res.push_back({{"quantity", r.target.quantity}, {"unit", r.unit},        {"target", r.target.value},
                   {"sigma", r.target.sigma},       {"sigma_given", r.target.sigma_given},
                   {"initial", r.initial},          {"fitted", r.fitted},    {"normalised_residual", r.normalised},
                   {"met", r.met}});
    csv << fmt::format("{},{},{:.10g},{:.6g},{},{:.10g},{:.10g},{:.6g},{}\n", csv_field(r.target.quantity), r.unit,
                       io::finite(r.target.value, "target"), io::finite(r.target.sigma, "target sigma"),
                       r.target.sigma_given ? "true" : "false", io::finite(r.initial, "initial quantity"),
                       io::finite(r.fitted, "fitted quantity"), io::finite(r.normalised, "normalised residual"),
                       r.met ? "true" : "false");
  }
  csv.close();
  nlohmann::json check = nullptr;
  if (!f.check_solver.empty()) {
    check = nlohmann::json{{"solver", f.check_solver}, {"quantities", nlohmann::json::array()}};
    for (const auto& c : f.check)
      check["quantities"].push_back({{"quantity", c.quantity}, {"unit", c.unit}, {"target", c.target},
                                     {"model", c.model}, {"rod", c.rod ? nlohmann::json(*c.rod) : nlohmann::json(nullptr)}});
  }
  io::write_json_file(d / "calibration.json",
                      nlohmann::json{{"parameters", params},
                                     {"correlation", f.correlation},
                                     {"residuals", res},
                                     {"chi2_initial", f.chi2_initial},
                                     {"chi2", f.chi2},
                                     {"iterations", f.iterations},
                                     {"evaluations", f.evaluations},
                                     {"rejected_evaluations", f.rejected},
                                     {"stop_reason", f.stop_reason},
                                     {"met", f.met},
                                     {"verdict", f.verdict},
                                     {"fitted_overrides", f.fitted_overrides},
                                     {"check", check}});
  auto toml = io::open_out(d / "fitted.toml");
  toml << "# Written by smawave calibrate: the case " << (src.path.empty() ? src.name : src.path)
       << " with the fitted values (every key resolved;\n# runnable as it is). Fitted:";
  for (const auto& o : f.fitted_overrides) toml << " " << o;
  toml << "\n# " << f.verdict << "\n";
  toml << f.fitted.resolved_toml;
  toml.close();
  if (plots) {
    std::string note;
    io::run_plot_script("plot_calibration.py", {dir}, note);  // recorded in figure_log()
  }
}

}  // namespace smawave::calibrate
