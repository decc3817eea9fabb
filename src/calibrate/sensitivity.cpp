// smawave sensitivity: d quantity / d parameter two ways (docs/calibration.md).
//  cvodes:      the point ODE's forward sensitivities by CVODES (point_sensitivity) along the
//               backbone's path, d sigma / dp (eps); the reference is then run on the
//               backbone perturbed to first order, sigma +- h d sigma/dp, and differenced: the
//               backbone's derivative is CVODES', the reference map's is a central difference
//               on an exactly linearised curve. Point stresses: CVODES' d sigma / dp directly.
//  differences: central differences of full runs at p (1 +- h): the rod solver's measured
//               waves (differences:<rod>), the backbone's char speeds (differences:backbone)
//               and the point path (differences:point).
// h = cbrt(solver.rtol) clamped to [1e-4, 0.05] (the optimal central-difference step for a
// quantity carrying a relative error rtol), or --step.
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "detail.hpp"
#include "smawave/config/case.hpp"
#include "smawave/calibrate/calibrate.hpp"
#include "smawave/core/error.hpp"
#include "smawave/core/text.hpp"
#include "smawave/io/output.hpp"
#include "smawave/workflows/run.hpp"
#include "smawave/reference/reference.hpp"
#include "smawave/rod/run.hpp"

namespace smawave::calibrate {

double difference_step(const Scene& s) { return std::clamp(std::cbrt(s.solver.rtol), 1e-4, 0.05); }

namespace {

using detail::interp;

struct Side {
  bool ok = false;
  double h = 0.0;  // signed step actually taken (key unit)
  Quantities q;
};

// Rows of one method and parameter from the base quantities and the +-h quantities.
void add_rows(SensitivityTable& t, const Parameter& p, const std::string& method, const Quantities& base,
              const Side& plus, const Side& minus) {
  for (const auto& q : base) {
    const Quantity* a = plus.ok ? find(plus.q, q.name) : nullptr;
    const Quantity* b = minus.ok ? find(minus.q, q.name) : nullptr;
    double d;
    if (a && b) d = (a->value - b->value) / (plus.h - minus.h);
    else if (a) d = (a->value - q.value) / plus.h;
    else if (b) d = (b->value - q.value) / minus.h;
    else {
      t.notes.push_back(fmt::format("{} ({}): {} exists only at the scene's value, no derivative", q.name, method, p.key));
      continue;
    }
    SensitivityRow r;
    r.quantity = q.name;
    r.unit = q.unit;
    r.parameter = p.key;
    r.parameter_unit = p.unit;
    r.method = method;
    r.value = q.value;
    r.derivative = d;
    r.elasticity = q.value != 0.0 ? p.value / q.value * d : 0.0;
    t.rows.push_back(r);
  }
}

// The backbone at p + h to first order, from CVODES' sensitivities: every stage boundary of the
// dense curve moves to its event's strain and stress (total derivatives at the event); the
// vertices between two boundaries move with them (affinely in strain), and their stress is
// sigma + h dsigma/dp + sigma' d eps (the slope within the stage): a kink keeps its stage.
reference::Curve perturbed(const reference::Curve& dense, const PointSensitivity& ps, std::size_t k, double h,
                           std::vector<std::string>& notes) {
  reference::Curve c = dense;
  const std::size_t n = dense.size();
  std::vector<std::size_t> b{0};
  for (std::size_t i = 1; i + 1 < n; ++i)
    if (dense.stage[i] != dense.stage[i - 1]) b.push_back(i);
  b.push_back(n - 1);
  std::vector<double> de(b.size(), 0.0), ds(b.size(), 0.0);
  std::vector<bool> matched(b.size(), false);
  for (std::size_t j = 1; j + 1 < b.size(); ++j) {
    const double e = dense.eps[b[j]];
    const PointSensitivity::Event* best = nullptr;
    for (const auto& ev : ps.events)
      if (std::abs(ev.eps - e) <= std::max(2e-3, 0.05 * e) && (!best || std::abs(ev.eps - e) < std::abs(best->eps - e)))
        best = &ev;
    if (best) {
      de[j] = best->deps[k];
      ds[j] = best->dsigma[k];
      matched[j] = true;
    } else {
      notes.push_back(fmt::format("cvodes: no event of the point path at the backbone's stage boundary eps = {:.4g}: "
                                  "it is held at its strain", e));
    }
  }
  for (std::size_t j = 0; j + 1 < b.size(); ++j) {
    const std::size_t i0 = b[j], i1 = b[j + 1];
    const double e0 = dense.eps[i0], e1 = dense.eps[i1];
    for (std::size_t i = i0; i <= i1; ++i) {
      if ((i == i0 && matched[j]) || (i == i1 && matched[j + 1])) continue;
      const double w = (dense.eps[i] - e0) / (e1 - e0);
      const double d_eps = h * (de[j] + w * (de[j + 1] - de[j]));
      const std::size_t lo = i > i0 ? i - 1 : i, hi = i < i1 ? i + 1 : i;
      const double slope = hi > lo ? (dense.sigma[hi] - dense.sigma[lo]) / (dense.eps[hi] - dense.eps[lo]) : 0.0;
      c.eps[i] = dense.eps[i] + d_eps;
      c.sigma[i] = dense.sigma[i] + h * interp(ps.eps, ps.dsigma[k], dense.eps[i]) + slope * d_eps;
    }
    if (matched[j]) {
      c.eps[i0] = dense.eps[i0] + h * de[j];
      c.sigma[i0] = dense.sigma[i0] + h * ds[j];
    }
  }
  if (matched.back()) {
    c.eps[n - 1] = dense.eps[n - 1] + h * de.back();
    c.sigma[n - 1] = dense.sigma[n - 1] + h * ds.back();
  }
  for (std::size_t i = 1; i < n; ++i)
    if (!(c.eps[i] > c.eps[i - 1]) || !(c.sigma[i] > c.sigma[i - 1]))
      throw SolverError("cvodes", "perturbed backbone", -1, "NOT_MONOTONE", 0.0,
                        fmt::format("the backbone perturbed by {:g} of the key is not increasing at eps = {:.4g}; "
                                    "use a smaller --step", h, dense.eps[i]));
  return c;
}

}  // namespace

namespace {

// One side of a central difference: p (1 +- h), or +-h for a zero value; a side the schema refuses
// or a solver cannot do is left out (a note; the derivative is then one-sided).
template <class Eval>
Side side(const CaseSource& src, SensitivityTable& t, const Parameter& p, double sign, Eval&& eval) {
  Side sd;
  sd.h = sign * t.rel_step * (p.value != 0.0 ? std::abs(p.value) : 1.0);
  try {
    const io::LoadedCase lc = src.load({override_of(p.key, p.value + sd.h)});
    sd.q = eval(lc.scene, sd.h);
    sd.ok = true;
  } catch (const InputError& e) {
    t.notes.push_back(fmt::format("{} = {}: {} (one-sided difference)", p.key, p.value + sd.h, e.reason()));
  } catch (const SolverError& e) {
    t.notes.push_back(fmt::format("{} = {}: {} (one-sided difference)", p.key, p.value + sd.h, e.what()));
  }
  return sd;
}

// The point stresses' CVODES derivatives for parameter k, from the point paths.
void point_rows(const Parameter& p, std::size_t k, const std::vector<double>& strains,
                const std::vector<PointSensitivity>& point_paths, SensitivityTable& t) {
  for (double e : strains)
    for (const auto& path : point_paths) {
      if (!(e * path.eps.back() > 0.0)) continue;
      SensitivityRow r;
      r.quantity = detail::strain_name(e);
      r.unit = "MPa";
      r.parameter = p.key;
      r.parameter_unit = p.unit;
      r.method = "cvodes";
      r.value = interp(path.eps, path.sigma, e) * 1e-6;
      r.derivative = interp(path.eps, path.dsigma[k], e) * 1e-6;
      r.elasticity = r.value != 0.0 ? p.value / r.value * r.derivative : 0.0;
      t.rows.push_back(r);
    }
}

// (a) CVODES: the backbone's and the point paths' forward sensitivities.
void cvodes_rows(const CaseSource& src, const Scene& s0, const std::vector<double>& strains, SensitivityTable& t) {
  std::vector<std::string> cv_keys;
  for (const auto& p : t.params)
    if (cvodes_supports(p.key)) cv_keys.push_back(p.key);
    else t.notes.push_back(p.key + ": not a key CVODES differentiates (the point path's own rate or a solver option); differences only");
  if (cv_keys.empty()) return;
  const reference::Curve dense = reference_backbone(s0);
  QuantityOptions qo;
  const Quantities base = reference_quantities(s0, qo, &dense);
  const auto ps = point_sensitivity(s0, cv_keys, s0.material.nominal_strain_rate, dense.eps.back(),
                                    std::max(4000, static_cast<int>(dense.size())));
  // Point path at [point] strain_rate: one path per sign of the strains.
  std::vector<PointSensitivity> point_paths;
  for (double sign : {1.0, -1.0}) {
    double emax = 0.0;
    for (double e : strains) emax = std::max(emax, sign * e);
    if (emax > 0.0)
      point_paths.push_back(point_sensitivity(s0, cv_keys, s0.point.strain_rate, sign * emax,
                                              std::max(2000, static_cast<int>(emax / 2e-5))));
  }
  for (std::size_t k = 0; k < cv_keys.size(); ++k) {
    const Parameter& p = *std::find_if(t.params.begin(), t.params.end(), [&](const Parameter& x) { return x.key == cv_keys[k]; });
    auto eval = [&](const Scene& s, double h) {
      if (!ps.seen[k]) return reference_quantities(s, qo, &dense);
      const reference::Curve c = perturbed(dense, ps, k, h, t.notes);
      return reference_quantities(s, qo, &c);
    };
    const Side plus = side(src, t, p, 1.0, eval), minus = side(src, t, p, -1.0, eval);
    add_rows(t, p, "cvodes", base, plus, minus);
    point_rows(p, k, strains, point_paths, t);
  }
  t.notes.push_back(fmt::format("cvodes: backbone path {} steps, {} right-hand sides (with the sensitivities' "
                                "difference quotients)", ps.steps, ps.rhs_evals));
}

// (b) Differences of full runs: the rod (unless "none"), the backbone, the point path.
void difference_rows(const CaseSource& src, const Scene& s0, const std::vector<double>& strains,
                     const std::string& rod, SensitivityTable& t) {
  auto with_rod = [&](const Scene& s) {
    return config::edit_scene(s, [&](Scene& r) { r.solver.rod = id_of(rod_solvers(), rod, "--rod"); }, "--rod");
  };
  Quantities base_rod, base_bb, base_pt;
  if (rod != "none") base_rod = rod_quantities(with_rod(s0), workflows::run(with_rod(s0)));
  detail::add_char_speeds(reference_backbone(s0), s0.rod.density, base_bb);
  detail::add_point_stresses(s0, strains, base_pt);
  for (const auto& p : t.params) {
    auto eval_rod = [&](const Scene& s, double) { return rod_quantities(with_rod(s), workflows::run(with_rod(s))); };
    auto eval_bb = [&](const Scene& s, double) {
      Quantities q;
      detail::add_char_speeds(reference_backbone(s), s.rod.density, q);
      return q;
    };
    auto eval_pt = [&](const Scene& s, double) {
      Quantities q;
      detail::add_point_stresses(s, strains, q);
      return q;
    };
    if (rod != "none")
      add_rows(t, p, "differences:" + rod, base_rod, side(src, t, p, 1.0, eval_rod), side(src, t, p, -1.0, eval_rod));
    add_rows(t, p, "differences:backbone", base_bb, side(src, t, p, 1.0, eval_bb), side(src, t, p, -1.0, eval_bb));
    add_rows(t, p, "differences:point", base_pt, side(src, t, p, 1.0, eval_pt), side(src, t, p, -1.0, eval_pt));
  }
}

}  // namespace

SensitivityTable sensitivity(const CaseSource& src, const std::vector<std::string>& specs, const SensitivityOptions& o) {
  const io::LoadedCase lc0 = src.load();
  const Scene& s0 = lc0.scene;
  SensitivityTable t;
  t.params = parse_parameters(specs, lc0);
  t.rel_step = o.rel_step > 0.0 ? o.rel_step : difference_step(s0);
  const std::vector<double> strains = o.point_strains.empty() ? default_point_strains(s0) : o.point_strains;
  for (double e : strains)
    if (e == 0.0) throw InputError("--strains", "point_stress", "0", "a point strain must not be zero");
  std::string rod = o.rod.empty() ? name_of(s0.solver.rod) : o.rod;
  if (rod != "none" && !find_entry(rod_solvers(), rod))
    throw InputError("--rod", "--rod", rod, "expected mpm, mol, reference or none");
  cvodes_rows(src, s0, strains, t);
  difference_rows(src, s0, strains, rod, t);
  return t;
}

void write_sensitivity(const std::string& dir, const SensitivityTable& t, bool plots) {
  auto out = io::open_out(std::filesystem::path(dir) / "sensitivity.csv");
  out << "quantity,unit,parameter,parameter_unit,parameter_value,value,derivative,elasticity,method\n";
  for (const auto& r : t.rows) {
    double pv = 0.0;
    for (const auto& p : t.params)
      if (p.key == r.parameter) pv = p.value;
    out << fmt::format("{},{},{},{},{:.10g},{:.10g},{:.8g},{:.6g},{}\n", csv_field(r.quantity), r.unit, r.parameter,
                       r.parameter_unit, io::finite(pv, "sensitivity parameter"),
                       io::finite(r.value, "sensitivity value " + r.quantity),
                       io::finite(r.derivative, "sensitivity derivative " + r.quantity + " / " + r.parameter),
                       io::finite(r.elasticity, "sensitivity elasticity " + r.quantity), r.method);
  }
  out.close();
  if (plots) {
    std::string note;
    io::run_plot_script("plot_sensitivity.py", {dir}, note);  // recorded in figure_log()
  }
}

}  // namespace smawave::calibrate
