// Point driver: see include/smawave/point/driver.hpp.
#include "smawave/point/driver.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "smawave/core/error.hpp"
#include "smawave/core/progress.hpp"

namespace smawave {

namespace {
constexpr NamedChoice<PathControl> kControls[] = {{PathControl::strain, "strain"}, {PathControl::stress, "stress"}};
}  // namespace

std::span<const NamedChoice<PathControl>> path_controls() { return kControls; }
std::string name_of(PathControl v) { return name_of(path_controls(), v); }

namespace {

struct Walker {
  const Model1D& m;
  PointIntegrator& integ;
  State1D y;
  PointHint hint;
  double t = 0.0, strain = 0.0, eps_dot = 0.0;
  std::vector<PointRow> rows;

  void record() {
    rows.push_back({t, strain, y.stress, y.eps_tr, y.eps_p, m.n(y), y.R, m.stage(y, eps_dot), 0.0});
  }
  double t_end = 0.0;  // for the progress line
  long calls = 0;
  void advance(double rate, double dt) {
    integ.advance(y, rate, dt, &hint);
    eps_dot = rate;
    strain += rate * dt;
    t += dt;
    if ((++calls & 1023) == 0) progress::report(integ.name().data(), t, t_end, calls, dt);
  }
};

void fill_speeds(std::vector<PointRow>& rows, double density) {
  const std::size_t n = rows.size();
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t a = i == 0 ? 0 : i - 1, b = i + 1 < n ? i + 1 : i;
    const double de = rows[b].strain - rows[a].strain;
    const double ds = rows[b].stress - rows[a].stress;
    const double k = de != 0.0 ? ds / de : 0.0;
    rows[i].speed = k > 0.0 && density > 0.0 ? std::sqrt(k / density) : 0.0;
  }
}

// The case load checks point.strain_rate_per_s, strain_max, stress_max_MPa and samples; a path
// built in code that breaks them is a bug in its caller.
void require_valid(const PointPath& p) {
  const bool peak = p.control == PathControl::strain ? std::abs(p.strain_max) > 0.0 : std::abs(p.stress_max) > 0.0;
  if (!(std::abs(p.strain_rate) > 0.0) || !peak || p.samples < 2 || !(p.max_strain_increment > 0.0))
    throw InternalError(fmt::format("drive_point: a path with a zero rate or peak, {} samples or a nonpositive "
                                    "strain increment (the case load checks point.*)",
                                    p.samples));
}

// Calls per output interval so that each call moves at most max_strain_increment.
int calls_per_row(double interval, double rate, double max_de) {
  return std::max(1, static_cast<int>(std::ceil(interval * std::abs(rate) / max_de - 1e-9)));
}

void drive_strain(Walker& w, const PointPath& p) {
  const double rate = std::abs(p.strain_rate) * (p.strain_max < 0.0 ? -1.0 : 1.0);
  const double T = p.strain_max / rate;
  const int rows = p.samples - 1;
  const double interval = T / rows;
  const int k = calls_per_row(interval, rate, p.max_strain_increment);
  const double dt = interval / k;
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < k; ++c) w.advance(rate, dt);
    w.record();
  }
  if (!p.unload) return;
  const double peak = std::abs(w.y.stress);
  const double sgn0 = w.y.stress < 0.0 ? -1.0 : 1.0;
  // Unload until the stress changes sign; bounded by twice the loading time.
  const long max_calls = 2L * rows * k + 10;
  int c = 0;
  for (long i = 0; i < max_calls; ++i) {
    State1D y0 = w.y;
    const double t0 = w.t, e0 = w.strain;
    w.advance(-rate, dt);
    if (sgn0 * w.y.stress <= 0.0) {
      // Shorten this call so that the stress ends at zero (secant on the call length).
      double h_lo = 0.0, s_lo = sgn0 * y0.stress, h_hi = dt, s_hi = sgn0 * w.y.stress;
      for (int it = 0; it < 40 && std::abs(s_hi) > 1e-10 * peak; ++it) {
        const double h = h_lo + (h_hi - h_lo) * s_lo / (s_lo - s_hi);
        w.y = y0;
        w.t = t0;
        w.strain = e0;
        w.advance(-rate, h);
        const double s = sgn0 * w.y.stress;
        if (s > 0.0) { h_lo = h; s_lo = s; } else { h_hi = h; s_hi = s; }
        if (std::abs(s) <= 1e-10 * peak) break;
      }
      w.record();
      return;
    }
    if (++c == k) {
      w.record();
      c = 0;
    }
  }
  throw SolverError(std::string(w.integ.name()), "drive_point", -1, "UNLOAD_NOT_REACHED", w.t,
                    "the stress did not return to zero");
}

// One call that ends at the target stress: secant iteration on the call's strain rate.
void stress_call(Walker& w, double target, double dt, double& rate, double tol) {
  const State1D y0 = w.y;
  const double t0 = w.t, e0 = w.strain;
  auto attempt = [&](double r) {
    w.y = y0;
    w.t = t0;
    w.strain = e0;
    w.advance(r, dt);
    return w.y.stress - target;
  };
  double r1 = rate;
  double f1 = attempt(r1);
  if (std::abs(f1) <= tol) return;
  // second point: Newton with the integrator tangent
  const double k = std::max(w.integ.tangent(), 1e6);
  double r2 = r1 - f1 / (k * dt);
  double f2 = attempt(r2);
  for (int it = 0; it < 60 && std::abs(f2) > tol; ++it) {
    if (f2 == f1) break;
    const double r3 = r2 - f2 * (r2 - r1) / (f2 - f1);
    r1 = r2;
    f1 = f2;
    r2 = r3;
    f2 = attempt(r2);
  }
  if (!(std::abs(f2) <= tol))
    throw SolverError(std::string(w.integ.name()), "drive_point", -1, "STRESS_CONTROL", w.t,
                      "no strain rate reaches the target stress");
  rate = r2;
}

void drive_stress(Walker& w, const PointPath& p) {
  const double E = w.m.params().E_A;
  const double srate = E * std::abs(p.strain_rate) * (p.stress_max < 0.0 ? -1.0 : 1.0);
  const double T = p.stress_max / srate;
  const int rows = p.samples - 1;
  const double interval = T / rows;
  const int k = calls_per_row(interval, p.strain_rate, p.max_strain_increment);
  const double dt = interval / k;
  const double tol = 1e-9 * std::abs(p.stress_max);
  double rate = srate / E;
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < k; ++c) {
      const double target = p.stress_max * (static_cast<double>(r * k + c + 1) / (rows * k));
      stress_call(w, target, dt, rate, tol);
    }
    w.record();
  }
  if (!p.unload) return;
  rate = -rate;
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < k; ++c) {
      const double target = p.stress_max * (1.0 - static_cast<double>(r * k + c + 1) / (rows * k));
      stress_call(w, target, dt, rate, tol);
    }
    w.record();
  }
}

}  // namespace

std::vector<PointRow> drive_point(const Model1D& model, PointIntegrator& integrator,
                                  const PointPath& path, double density) {
  require_valid(path);
  Walker w{model, integrator, State1D{}, PointHint{}, 0.0, 0.0, 0.0, {}};
  const double peak_strain = path.control == PathControl::strain ? path.strain_max : path.stress_max / model.params().E_A;
  w.t_end = std::abs(peak_strain / path.strain_rate) * (path.unload ? 2.0 : 1.0);
  w.rows.reserve(static_cast<std::size_t>(path.samples) * (path.unload ? 2 : 1) + 2);
  w.eps_dot = path.strain_rate;
  w.record();
  if (path.control == PathControl::strain) drive_strain(w, path);
  else drive_stress(w, path);
  fill_speeds(w.rows, density);
  return std::move(w.rows);
}

std::vector<std::pair<double, double>> backbone(const Model1D& model, PointIntegrator& integrator,
                                                double strain_rate, double strain_max,
                                                int samples) {
  PointPath p;
  p.control = PathControl::strain;
  p.strain_rate = strain_rate;
  p.strain_max = strain_max;
  p.samples = samples;
  const auto rows = drive_point(model, integrator, p, 0.0);
  std::vector<std::pair<double, double>> out;
  out.reserve(rows.size());
  const double s = strain_max < 0.0 ? -1.0 : 1.0;
  double ext = 0.0;
  for (const auto& r : rows) {
    ext = std::max(ext, s * r.stress);
    out.emplace_back(r.strain, s * ext);
  }
  return out;
}

}  // namespace smawave
