// The quantities a scene measures (names in calibrate.hpp), by the fast model (the exact
// reference on the scene's backbone, the point path) and from a rod run's measured tables.
#include <algorithm>
#include <cmath>
#include <map>

#include <fmt/format.h>

#include "detail.hpp"
#include "smawave/config/case.hpp"
#include "smawave/calibrate/calibrate.hpp"
#include "smawave/core/error.hpp"
#include "smawave/core/units.hpp"
#include "smawave/point/driver.hpp"
#include "smawave/reference/reference.hpp"

namespace smawave::calibrate {

std::vector<double> default_point_strains(const Scene& s) {
  const double e = s.point.strain_max;
  return {0.25 * e, 0.5 * e, e};
}

namespace detail {

std::string strain_name(double eps) { return fmt::format("point_stress@{}", eps); }
std::string gauge_name(double x) { return fmt::format("arrival@{}", x); }

std::vector<StageMid> stage_mids(const reference::Curve& c) {
  std::vector<StageMid> out;
  std::map<int, std::pair<double, double>> range;  // stage -> [eps first, eps last]
  for (std::size_t i = 0; i + 1 < c.size(); ++i) {
    if (c.stage[i] == Stage::mixed) continue;
    const int k = static_cast<int>(c.stage[i]);
    auto it = range.find(k);
    if (it == range.end()) range[k] = {c.eps[i], c.eps[i + 1]};
    else it->second.second = c.eps[i + 1];
  }
  for (const auto& [k, r] : range) {
    if (!(r.second - r.first > 1e-9)) continue;
    out.push_back({static_cast<Stage>(k), 0.5 * (r.first + r.second), 0.5 * (r.second - r.first)});
  }
  return out;
}

double tangent_at(const std::vector<double>& eps, const std::vector<double>& y, double e, double half) {
  return (interp(eps, y, e + half) - interp(eps, y, e - half)) / (2.0 * half);
}

double interp(const std::vector<double>& x, const std::vector<double>& y, double v) {
  if (x.size() < 2) throw InternalError("calibrate: interpolation on fewer than two points");
  const bool up = x.back() > x.front();
  auto it = up ? std::lower_bound(x.begin(), x.end(), v)
               : std::lower_bound(x.begin(), x.end(), v, [](double a, double b) { return a > b; });
  std::size_t i = static_cast<std::size_t>(std::clamp<std::ptrdiff_t>(it - x.begin(), 1, static_cast<std::ptrdiff_t>(x.size()) - 1));
  const double w = (v - x[i - 1]) / (x[i] - x[i - 1]);
  return y[i - 1] + w * (y[i] - y[i - 1]);
}

double char_half_width(const StageMid& m) { return 0.25 * m.half_width; }

void add_char_speeds(const reference::Curve& c, double rho, Quantities& q) {
  for (const auto& m : stage_mids(c)) {
    const double Et = tangent_at(c.eps, c.sigma, m.eps, char_half_width(m));
    q.push_back({"char_speed:" + std::string(stage_name(m.stage)), "m/s", reference::tangent_speed(Et, rho)});
  }
}

void add_point_stresses(const Scene& s, const std::vector<double>& strains, Quantities& q) {
  if (strains.empty()) return;
  for (double sign : {1.0, -1.0}) {
    double emax = 0.0;
    for (double e : strains)
      if (e * sign > emax) emax = e * sign;
    if (emax == 0.0) continue;
    const Model1D model(s.material, s.physics);
    auto integ = make_point_integrator(s.solver.point_integrator, model, s.solver.point);
    PointPath path;
    path.control = PathControl::strain;
    path.strain_rate = std::abs(s.point.strain_rate);
    path.strain_max = sign * emax;
    path.samples = std::max(2000, static_cast<int>(emax / 2e-5));
    const auto rows = drive_point(model, *integ, path, s.rod.density);
    std::vector<double> e, sig;
    for (const auto& r : rows) {
      if (!e.empty() && !(sign * r.strain > sign * e.back())) continue;
      e.push_back(r.strain);
      sig.push_back(r.stress);
    }
    for (double x : strains)
      if (x * sign > 0.0) q.push_back({strain_name(x), "MPa", units::Pa_to_MPa(interp(e, sig, x))});
  }
  for (double x : strains)
    if (x == 0.0) throw InputError("--strains", "point_stress", "0", "a point strain must not be zero");
}

// Waves by kind, numbered in the order of the table: speed:KIND[#k], plateau:KIND[#k].
void add_waves(const std::vector<Wave>& waves, Quantities& q) {
  std::map<std::string, int> seen;
  for (const auto& w : waves) {
    const int k = ++seen[w.kind];
    const std::string id = w.kind + (k > 1 ? fmt::format("#{}", k) : std::string());
    q.push_back({"speed:" + id, "m/s", w.speed});
    q.push_back({"plateau:" + id, "MPa", units::Pa_to_MPa(w.stress_behind)});
  }
}

// Arrival of the first wave's front at each gauge from the exact wave table (a sharp front: its
// half level passes with it): born_t + (L - x) / leading speed.
void add_exact_arrivals(const Scene& s, const std::vector<Wave>& waves, Quantities& q) {
  const Wave* first = nullptr;
  for (const auto& w : waves)
    if (w.kind.rfind("reflected_", 0) != 0 &&
        (!first || w.born_t < first->born_t ||
         (w.born_t == first->born_t && std::max(w.speed_leading, w.speed) > std::max(first->speed_leading, first->speed))))
      first = &w;
  if (!first) return;
  const double c = first->speed_leading > 0.0 ? first->speed_leading : first->speed;
  for (double x : s.output.gauges) q.push_back({gauge_name(x), "ms", units::s_to_ms(first->born_t + (s.rod.length - x) / c)});
}

}  // namespace detail

using namespace detail;

Quantities reference_quantities(const Scene& s0, const QuantityOptions& o, const reference::Curve* dense) {
  Quantities q;
  if (o.waves) {
    // The waves' speeds and plateaus are those at their birth: end just after the last load step.
    const Scene s = !o.trim ? s0 : config::edit_scene(s0, [](Scene& e) {
      const auto& bt = e.loading.history.breakpoints();
      const double last = bt.empty() ? 0.0 : std::max(0.0, bt.back());
      e.output.end_time = std::min(e.output.end_time, last + 0.02 * e.output.end_time);
      e.output.profile_times = {e.output.end_time};
    }, "calibrate: waves at their birth");
    const reference::Curve own = dense ? reference::Curve{} : reference_backbone(s);
    const reference::Curve& curve = dense ? *dense : own;
    const RodResult r = run_reference(s, curve);
    // The waves born at the loaded end or, reflected, at the fixed end (not those of interactions).
    std::vector<Wave> waves;
    const double L = s.rod.length;
    for (const auto& w : r.exact_waves)
      if (std::abs(w.born_x - L) <= 1e-9 * L || std::abs(w.born_x) <= 1e-9 * L) waves.push_back(w);
    add_waves(waves, q);
    if (r.exact_reflection.present)
      q.push_back({"reflected_increment", "MPa", units::Pa_to_MPa(r.exact_reflection.reflected_increment)});
    add_exact_arrivals(s, waves, q);
    add_char_speeds(curve, s.rod.density, q);
  }
  add_point_stresses(s0, o.point_strains, q);
  return q;
}

Quantities rod_quantities(const Scene& s, const workflows::RunOutput& run) {
  const RodResult& r = run.result;
  const analysis::Measurements& m = run.measured;
  Quantities q;
  std::vector<Wave> waves;
  const double L = s.rod.length;
  for (const auto& w : m.waves)
    if (r.solver != "reference" || std::abs(w.born_x - L) <= 1e-9 * L || std::abs(w.born_x) <= 1e-9 * L)
      waves.push_back(w);
  add_waves(waves, q);
  if (m.reflection.present) q.push_back({"reflected_increment", "MPa", units::Pa_to_MPa(m.reflection.reflected_increment)});
  if (r.solver == "reference") {
    add_exact_arrivals(s, waves, q);
    return q;
  }
  // Arrival: where the gauge's stress first passes half the first wave's plateau (interpolated).
  const Wave* first = nullptr;
  for (const auto& w : waves)
    if (w.kind.rfind("reflected_", 0) != 0 && (!first || w.born_t < first->born_t)) first = &w;
  if (first && first->stress_behind != 0.0)
    for (const auto& g : r.gauges) {
      const double level = 0.5 * first->stress_behind;
      for (std::size_t i = 1; i < g.t.size(); ++i)
        if (std::abs(g.stress[i]) >= std::abs(level) && std::abs(g.stress[i - 1]) < std::abs(level)) {
          const double w = (std::abs(level) - std::abs(g.stress[i - 1])) / (std::abs(g.stress[i]) - std::abs(g.stress[i - 1]));
          q.push_back({gauge_name(g.x), "ms", units::s_to_ms(g.t[i - 1] + w * (g.t[i] - g.t[i - 1]))});
          break;
        }
    }
  return q;
}

}  // namespace smawave::calibrate
