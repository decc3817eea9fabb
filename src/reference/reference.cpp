// run_reference: the exact (front-tracking) solution of a scene's rod, sampled like the rod
// solvers' output. Method and validity: docs/reference.md.
//
// The scene is solved in the loading direction (tension: as is; compression: the mirror image
// eps -> -eps, v -> -v, sigma -> -sigma, which maps solutions of the p-system onto solutions),
// on a polygon of Scene.solver.reference_segments segments of the backbone
// (Scene.solver.backbone = "driven" | "rate_independent").
#include "smawave/reference/reference.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include <fmt/format.h>

#include "smawave/core/sampling.hpp"
#include "smawave/core/clock.hpp"
#include "smawave/core/error.hpp"
#include "smawave/core/units.hpp"
#include "smawave/reference/backbone.hpp"
#include "smawave/reference/front_tracking.hpp"

namespace smawave {

namespace ref = reference;

namespace {

constexpr int kRampSubsteps = 50;  // a ramp is replaced by this many steps per interval

// Piecewise-constant steps of the loading history, in the loading direction (sign s applied).
void history_steps(const History& h, double s, std::vector<double>& times,
                   std::vector<double>& values) {
  const auto& bt = h.breakpoints();
  if (!h.ramp()) {
    for (std::size_t k = 0; k < bt.size(); ++k) {
      times.push_back(std::max(bt[k], 0.0));
      values.push_back(s * h.values()[k]);
    }
    return;
  }
  std::vector<double> knots;
  if (bt.front() > 0.0) knots.push_back(0.0);
  knots.insert(knots.end(), bt.begin(), bt.end());
  for (std::size_t k = 0; k + 1 < knots.size(); ++k) {
    const double dt = (knots[k + 1] - knots[k]) / kRampSubsteps;
    for (int j = 0; j < kRampSubsteps; ++j) {
      times.push_back(knots[k] + j * dt);
      values.push_back(s * h.value(knots[k] + (j + 0.5) * dt));
    }
  }
  times.push_back(knots.back());
  values.push_back(s * h.value(knots.back()));
}

std::string kind_of(const ref::WaveRecord& w) {
  std::string base =
      w.stage == Stage::mixed ? std::string("composite") : std::string(stage_name(w.stage));
  return w.family > 0 ? "reflected_" + base : base;
}

// The key that holds the load values, and a value in the key's unit (for messages).
std::string traction_key(const Scene& sc) {
  return sc.loading.kind == LoadKind::traction ? "loading.values_MPa" : "loading.values_m_per_s";
}
double load_value(const Scene& sc, double v) {
  return sc.loading.kind == LoadKind::traction ? units::Pa_to_MPa(v) : v;
}

}  // namespace

ReferenceValidity reference_validity(const Scene& s) {
  const auto& ph = s.physics;
  if (!ph.transformation && !ph.plasticity)
    return {true, "exact: an elastic scene, whose characteristic solution is exact"};
  // A traction load that stays elastic even where the fixed end doubles it.
  const double threshold = ph.transformation ? s.material.sigma_s0_tr : s.material.sigma_y0_p;
  if (s.loading.kind == LoadKind::traction && !s.loading.history.empty() &&
      2.0 * s.loading.history.max_abs() < threshold)
    return {true, fmt::format("exact: twice the load ({:g} MPa, the stress after reflection) stays below the first "
                              "threshold ({:g} MPa), so the rod stays elastic",
                              units::Pa_to_MPa(2.0 * s.loading.history.max_abs()), units::Pa_to_MPa(threshold))};
  const double sigma_s = s.material.sigma_s0_tr;
  double z = ph.transformation ? s.material.Z1 : 0.0;
  if (ph.plasticity) z = std::max(z, s.material.Z2);
  if (s.solver.backbone == Backbone::rate_independent && z <= kExactOverstress * sigma_s)
    return {true, fmt::format("exact in the rate-independent limit: overstress scale {:g} MPa is at most {:g} of "
                              "sigma_s0 = {:g} MPa",
                              units::Pa_to_MPa(z), kExactOverstress, units::Pa_to_MPa(sigma_s))};
  return {false, fmt::format("not exact for this scene: the solution on the {} backbone (the rate-independent "
                             "p-system of that curve); the viscous law (overstress scale {:g} MPa) spreads fronts into "
                             "relaxation waves whose speeds the backbone does not give",
                             name_of(s.solver.backbone), units::Pa_to_MPa(z))};
}

namespace {
// The loading direction (the sign of the largest load), after the checks every reference run
// makes of its history.
double loading_sign(const Scene& sc) {
  const auto& h = sc.loading.history;
  if (h.empty() || h.max_abs() == 0.0)
    throw InputError(sc.source, traction_key(sc), "0", "the reference needs a nonzero load");
  double sgn = 1.0;
  {
    double best = 0.0;
    for (double v : h.values())
      if (std::abs(v) > best) { best = std::abs(v); sgn = v < 0.0 ? -1.0 : 1.0; }
  }
  for (double v : h.values())
    if (v * sgn < 0.0)
      throw InputError(sc.source, traction_key(sc), fmt::format("{:g}", load_value(sc, v)),
                       "the reference covers monotone loading in one direction only");
  return sgn;
}
}  // namespace

ref::Curve reference_backbone(const Scene& sc) {
  loading_sign(sc);
  const bool traction = sc.loading.kind == LoadKind::traction;
  const double load_max = sc.loading.history.max_abs();
  // Range of the backbone: a reflection at the fixed end can double the stress.
  const double sigma_cap = traction ? 2.5 * load_max : 1e13;
  const double eps_cap = 0.5;
  return ref::scene_backbone(sc, sigma_cap, eps_cap, traction ? 1.05 * load_max : 0.0);
}

RodResult run_reference(const Scene& sc) {
  const RunClock clock;
  RodResult r = run_reference(sc, reference_backbone(sc));
  clock.write(r.stats);  // the backbone included
  return r;
}

namespace {

// The reference's output times: the profiles, and the gauges and x-t rows on the rod solvers'
// rule (core/sampling.hpp): x-t every output.xt_interval (auto: T / 300, 301 rows), gauges every
// min(x-t interval, T / 1000).
struct SampleTimes {
  std::vector<double> gauge, xt, all;  // all: every time above, sorted and unique
};
SampleTimes sample_times(const Scene& sc) {
  const double T = sc.output.end_time;
  SampleTimes st;
  const double xt_dt = xt_interval(sc.output.xt_interval, T);
  st.gauge = uniform_times(gauge_interval(xt_dt, T), T);
  st.xt = uniform_times(xt_dt, T);
  st.all = sc.output.profile_times;
  st.all.insert(st.all.end(), st.gauge.begin(), st.gauge.end());
  st.all.insert(st.all.end(), st.xt.begin(), st.xt.end());
  std::sort(st.all.begin(), st.all.end());
  st.all.erase(std::unique(st.all.begin(), st.all.end()), st.all.end());
  return st;
}

// The tracked solution in the scene's direction (sign sgn) at the sample times.
struct Solution {
  const ref::TrackingResult& tr;
  const std::vector<double>& times;  // the sample times of tr.snapshots
  const ref::Curve& poly;
  double sgn;
  const ref::Snapshot& at(double t) const {
    const auto it = std::lower_bound(times.begin(), times.end(), t);
    return tr.snapshots[static_cast<std::size_t>(it - times.begin())];
  }
  double stress(const ref::State& s) const { return sgn * poly.sigma_at(s.eps); }
};

// Profiles, gauges and the x-t field, sampled from the snapshots.
void sample_outputs(const Scene& sc, const Solution& sol, const SampleTimes& st, RodResult& out) {
  const double L = sc.rod.length, T = sc.output.end_time;
  const int npts = sc.output.profile_points > 0 ? sc.output.profile_points : std::max(sc.rod.cells, 200);
  std::vector<double> grid(static_cast<std::size_t>(npts));
  for (int i = 0; i < npts; ++i) grid[static_cast<std::size_t>(i)] = L * i / (npts - 1);
  for (double t : sc.output.profile_times) {
    if (t < 0.0 || t > T) continue;
    const auto& s = sol.at(t);
    Profile p;
    p.t = t;
    p.x = grid;
    for (double x : grid) {
      const auto state = s.at(x);
      p.stress.push_back(sol.stress(state));
      p.velocity.push_back(sol.sgn * state.v);
      p.strain.push_back(sol.sgn * state.eps);
    }
    out.profiles.push_back(std::move(p));
  }
  for (double xg : sc.output.gauges) {
    GaugeSeries g;
    g.x = xg;
    for (double t : st.gauge) {
      const auto state = sol.at(t).at(xg);
      g.t.push_back(t);
      g.stress.push_back(sol.stress(state));
      g.velocity.push_back(sol.sgn * state.v);
    }
    out.gauges.push_back(std::move(g));
  }
  const int ncol = sc.output.xt_columns > 0 ? sc.output.xt_columns : 200;  // output.xt_columns
  for (int i = 0; i < ncol; ++i) out.xt.x.push_back(L * i / (ncol - 1.0));
  out.xt.t = st.xt;
  for (double t : st.xt) {
    const auto& s = sol.at(t);
    for (double x : out.xt.x) out.xt.stress.push_back(sol.stress(s.at(x)));
  }
}

// Wave table: every wave born at an end of the rod or at a load step; waves born in
// interactions only if they carry at least 1% of the load. Returns the number left out.
int wave_table(const Solution& sol, double sig_scale, RodResult& out) {
  int minor = 0;
  for (const auto& w : sol.tr.waves) {
    const double sa = sol.stress(w.ahead), sb = sol.stress(w.behind);
    if (w.origin == ref::WaveRecord::Origin::interaction && std::abs(sb - sa) < 0.01 * sig_scale) {
      ++minor;
      continue;
    }
    Wave wv;
    wv.kind = kind_of(w);
    wv.speed_leading = w.speed_leading;
    wv.speed_trailing = w.speed_trailing;
    wv.speed = w.speed_mean;
    wv.stress_ahead = sa;
    wv.stress_behind = sb;
    wv.born_t = w.born_t;
    wv.born_x = w.born_x;
    wv.died_t = w.died_t;
    wv.died_x = w.died_x;
    wv.samples = w.fronts;
    out.exact_waves.push_back(wv);
  }
  return minor;
}

// Reflection at the fixed end (first arrival), eqs. (72b) and (74) with A_x -> infinity.
void first_reflection(const Solution& sol, double rho, RodResult& out) {
  if (!sol.tr.first_reflection.present) return;
  const auto& fr = sol.tr.first_reflection;
  const ref::Curve& poly = sol.poly;
  Reflection r;
  r.present = true;
  r.t = fr.t;
  r.incident = sol.stress(fr.incident);
  r.reflected_increment = sol.stress(fr.wall) - r.incident;
  const double C1 = ref::tangent_speed(poly.tangent(poly.segment(0.5 * fr.incident.eps)), rho);
  double C2 = C1;
  for (int wi : fr.waves) {
    const auto& w = sol.tr.waves[static_cast<std::size_t>(wi)];
    if (w.stage == Stage::transformation) { C2 = w.speed_mean; break; }
    C2 = std::min(C2, w.speed_trailing);
  }
  r.eq72b = r.incident;
  r.eq74 = C2 / C1 * r.incident;
  out.exact_reflection = r;
  out.stats["reflection_C1_m_per_s"] = C1;
  out.stats["reflection_C2_m_per_s"] = C2;
}

// Unloading outside an elastic stage (the first one, and the first one of at least 0.1% of the
// load: weak waves reflected in overtakings are of that kind), and a state past the backbone.
void validity_notes(const ref::TrackingResult& tr, double sig_scale, RodResult& out) {
  if (!tr.violations.empty()) {
    const auto first = tr.violations.front();
    double worst = 0.0;
    const ref::Violation* significant = nullptr;
    for (const auto& v : tr.violations) {
      worst = std::max(worst, v.dsigma);
      if (!significant && v.dsigma >= 1e-3 * sig_scale) significant = &v;
    }
    auto where = [](const ref::Violation& v) {
      return "t = " + std::to_string(units::s_to_ms(v.t)) + " ms, x = " + std::to_string(v.x) +
             " m (drop " + std::to_string(units::Pa_to_MPa(v.dsigma)) + " MPa)";
    };
    out.stats["unloading_first_s"] = first.t;
    out.stats["unloading_largest_MPa"] = units::Pa_to_MPa(worst);
    if (significant) out.stats["valid_until_s"] = significant->t;
    out.notes.push_back(
        "reference: " + std::to_string(tr.violations.size()) +
        " fronts unload a point outside an elastic stage (the model would unload elastically "
        "there, without reverse transformation; the reference follows the backbone): first at " +
        where(first) + ", largest drop " + std::to_string(units::Pa_to_MPa(worst)) + " MPa" +
        (significant ? "; the reference leaves its validity at " + where(*significant)
                     : std::string("; all below 0.1% of the load")));
  }
  if (tr.out_of_range) {
    out.notes.push_back("reference: a state leaves the backbone's strain range at t = " +
                        std::to_string(units::s_to_ms(tr.out_of_range->t)) + " ms, x = " +
                        std::to_string(tr.out_of_range->x) +
                        " m (the end segment is extended linearly)");
  }
}

}  // namespace

RodResult run_reference(const Scene& sc, const ref::Curve& dense) {
  const RunClock clock;
  const auto& h = sc.loading.history;
  const double sgn = loading_sign(sc);
  const bool traction = sc.loading.kind == LoadKind::traction;
  const double load_max = h.max_abs();
  if (traction && !(dense.sigma.back() > load_max))
    throw InputError(sc.source, traction_key(sc), fmt::format("{:g}", units::Pa_to_MPa(sgn * load_max)),
                     fmt::format("the load exceeds the largest stress of the {} backbone ({:g} MPa): no "
                                 "monotone-loading state carries it",
                                 name_of(sc.solver.backbone), units::Pa_to_MPa(sgn * dense.sigma.back())));
  const ref::Curve poly = ref::make_polygon(dense, sc.solver.reference_segments);

  ref::TrackingProblem tp;
  tp.length = sc.rod.length;
  tp.density = sc.rod.density;
  tp.traction = traction;
  history_steps(h, sgn, tp.step_times, tp.step_values);
  tp.end_time = sc.output.end_time;
  tp.keep_history = false;  // run_reference needs the waves and snapshots, not dead fronts
  const SampleTimes st = sample_times(sc);
  tp.sample_times = st.all;

  const ref::TrackingResult tr = ref::track_fronts(poly, tp);
  const Solution sol{tr, tp.sample_times, poly, sgn};
  RodResult out;
  out.solver = "reference";
  out.method = "front-tracking/" + name_of(sc.solver.backbone) + "/" +
               std::to_string(poly.size() - 1) + "-segments";
  sample_outputs(sc, sol, st, out);
  const double sig_scale = traction ? load_max : poly.sigma.back();
  const int minor = wave_table(sol, sig_scale, out);
  first_reflection(sol, sc.rod.density, out);

  out.stats["events"] = static_cast<double>(tr.events);
  out.stats["collisions"] = static_cast<double>(tr.collisions);
  out.stats["boundary_hits"] = static_cast<double>(tr.boundary_hits);
  out.stats["fronts_total"] = static_cast<double>(tr.fronts_born);
  out.stats["fronts_max_alive"] = static_cast<double>(tr.max_alive);
  out.stats["waves_total"] = static_cast<double>(tr.waves.size());
  out.stats["waves_minor"] = minor;
  out.stats["polygon_segments"] = static_cast<double>(poly.size() - 1);
  out.stats["backbone_max_stress_MPa"] = units::Pa_to_MPa(dense.sigma.back());
  out.stats["unloading_violations"] = static_cast<double>(tr.violations.size());
  clock.write(out.stats);  // cpu_s (thread CPU) and wall_s

  out.notes.push_back("reference: entropy solution of the p-system on the " + name_of(sc.solver.backbone) +
                      " backbone of monotone loading (front tracking on " +
                      std::to_string(poly.size() - 1) + " segments)");
  validity_notes(tr, sig_scale, out);
  return out;
}

}  // namespace smawave
