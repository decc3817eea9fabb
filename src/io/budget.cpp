// Cost estimates of a run (include/smawave/io/budget.hpp). The figures are upper estimates of
// what the solvers store (src/rod/mpm/mpm.cpp, src/rod/mol/mol.cpp, src/reference/reference.cpp,
// src/point/driver.cpp): per-cell state, the x-t field, gauges and profiles.
#include "smawave/io/budget.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "smawave/core/error.hpp"
#include "smawave/core/units.hpp"
#include "smawave/io/case.hpp"

namespace smawave::io {

namespace {

constexpr double kDouble = 8.0;
// Bytes per MPM particle (state, stress, strain, velocity, positions, point-integrator hint,
// grid share) and per MOL cell (eight unknowns in the ODE state, times the vectors of SUNDIALS'
// integrators and the cell fields). Measured upper bounds, not exact counts.
constexpr double kParticleBytes = 400.0;
constexpr double kMolCellBytes = 8.0 * kDouble * 40.0;

struct Component {
  double bytes;
  std::string key, what;
};


std::string size_text(double bytes) {
  if (bytes >= 1024.0 * 1024.0 * 1024.0) return fmt::format("{:.3g} GiB", bytes / (1024.0 * 1024.0 * 1024.0));
  return fmt::format("{:.3g} MiB", bytes / (1024.0 * 1024.0));
}

CostEstimate rod_cost(const Scene& s) {
  CostEstimate c;
  const double T = s.output.end_time, L = s.rod.length;
  const double cells = s.rod.cells;
  const double E = std::max(s.material.E_A, s.material.E_M);
  const double C = units::bar_speed(E, s.rod.density);
  const double h = L / cells;
  const double dxt = s.output.xt_interval > 0.0 ? s.output.xt_interval : T / 300.0;
  const double snapshots = std::floor(T / dxt) + 1.0;
  const RodSolver solver = s.solver.rod;
  std::vector<Component> parts;
  const double gauges = static_cast<double>(s.output.gauges.size());
  const double ptimes = static_cast<double>(std::max<std::size_t>(1, s.output.profile_times.size()));
  const std::string xt_key = s.output.xt_interval > 0.0 ? "output.xt_interval_ms" : "rod.cells";
  const std::string pp_key = s.output.profile_points > 0 ? "output.profile_points" : "rod.cells";
  if (solver == RodSolver::reference) {
    const double nxt = s.output.xt_interval > 0.0 ? std::max(2.0, snapshots) : 201.0;
    const double npts = s.output.profile_points > 0 ? s.output.profile_points : std::max(cells, 200.0);
    const double columns = s.output.xt_columns > 0 ? s.output.xt_columns : 200.0;
    parts.push_back({nxt * columns * kDouble * 2.0, xt_key, "the x-t field"});
    parts.push_back({ptimes * npts * 4.0 * kDouble, pp_key, "the profiles"});
    c.steps = 0.0;
  } else {
    double dt = 0.0;
    const double particles = solver == RodSolver::mpm ? cells * s.rod.particles_per_cell : cells;
    if (solver == RodSolver::mpm) {
      const double a = s.solver.mpm_viscosity_linear + mpm_extra_viscosity(s.solver);
      const double stable = h / (C * (std::sqrt(1.0 + a * a) + a));
      dt = s.solver.dt > 0.0 ? s.solver.dt : s.rod.cfl * stable;
      parts.push_back({particles * kParticleBytes, "rod.cells", "the particle state"});
      // Steps land on every x-t time as well.
      c.steps = std::max(T / dt, snapshots);
      const double gauge_rows = std::min(c.steps, 20000.0 + snapshots);
      parts.push_back({gauges * gauge_rows * 3.0 * kDouble, "rod.cells", "the gauges"});
    } else {
      dt = s.rod.cfl * h / C;
      parts.push_back({cells * kMolCellBytes, "rod.cells", "the cell state and the integrator's vectors"});
      c.steps = T / dt;
      const double dg = std::min(dxt, T / 1000.0);
      parts.push_back({gauges * (std::floor(T / dg) + 1.0) * 3.0 * kDouble, xt_key, "the gauges"});
    }
    const double columns = s.output.xt_columns > 0 ? std::min<double>(s.output.xt_columns, particles)
                                                   : std::min(cells, 400.0);
    parts.push_back({snapshots * columns * kDouble * 2.0, xt_key, "the x-t field"});
    const double npts = s.output.profile_points > 0 ? s.output.profile_points : particles;
    parts.push_back({ptimes * npts * 4.0 * kDouble, pp_key, "the profiles"});
    c.cell_steps = particles * c.steps;
    if (s.output.fields == FieldFormat::hdf5) {
      // fields.h5 before compression: per snapshot and point seven float64 fields, the int8
      // stage and (MPM) the position; snapshots every field_interval_ms or every step.
      const double fi = s.output.field_interval;
      const double snaps = (fi > 0.0 ? std::floor(T / fi) : c.steps) + 1.0;
      c.disk_bytes = snaps * particles * (7.0 * kDouble + 1.0 + (solver == RodSolver::mpm ? kDouble : 0.0));
      c.disk_key = fi > 0.0 ? "output.field_interval_ms" : "output.fields";
    }
    if (s.solver.dt > 0.0 && solver == RodSolver::mpm) c.steps_key = "solver.dt_us";
    else if (snapshots > T / dt) c.steps_key = "output.xt_interval_ms";
    else if (s.rod.cfl < 0.05) c.steps_key = "rod.cfl";
    else if (cells > 20000) c.steps_key = "rod.cells";
    else c.steps_key = "output.end_time_ms";
  }
  for (const auto& p : parts) c.bytes += p.bytes;
  const auto big = std::max_element(parts.begin(), parts.end(),
                                    [](const Component& a, const Component& b) { return a.bytes < b.bytes; });
  c.bytes_key = big->key;
  c.bytes_what = big->what;
  return c;
}

CostEstimate point_cost(const Scene& s) {
  CostEstimate c;
  const double de = 1e-5;  // PointPath::max_strain_increment
  const double samples = s.point.samples;
  const double strain = s.point.control == PathControl::stress ? std::abs(s.point.stress_max) / s.material.E_A
                                                    : std::abs(s.point.strain_max);
  const double passes = s.point.unload ? 2.0 : 1.0;
  const double calls = passes * std::max(samples, strain / de);
  double sub = 1.0;
  if (s.solver.point.fixed_step > 0.0) {
    const double call_dt = strain / std::abs(s.point.strain_rate) / std::max(samples, strain / de);
    sub = std::max(1.0, call_dt / s.solver.point.fixed_step);
  }
  c.steps = calls * sub;
  c.cell_steps = c.steps;
  c.steps_key = sub > 1.0 ? "solver.fixed_step_us"
                : strain / de > samples ? (s.point.control == PathControl::stress ? "point.stress_max_MPa" : "point.strain_max")
                                        : "point.samples";
  c.bytes = passes * samples * 10.0 * kDouble;
  c.bytes_key = "point.samples";
  c.bytes_what = "the point path's rows";
  return c;
}

}  // namespace

CostEstimate estimate_cost(const Scene& s, RunKind kind) {
  return kind == RunKind::point ? point_cost(s) : rod_cost(s);
}

void check_budget(const Scene& s, RunKind kind) {
  const CostEstimate c = estimate_cost(s, kind);
  const Limits& lim = s.limits;
  const double limit_bytes = lim.memory_GiB * 1024.0 * 1024.0 * 1024.0;
  if (c.bytes > limit_bytes)
    throw InputError(s.source, c.bytes_key, key_value_text(s, c.bytes_key),
                     fmt::format("needs about {} for {}; the limit is {} (raise limits.memory_GiB if you mean it)",
                                 size_text(c.bytes), c.bytes_what, size_text(limit_bytes)));
  const double limit_disk = lim.disk_GiB * 1024.0 * 1024.0 * 1024.0;
  if (c.disk_bytes > limit_disk)
    throw InputError(s.source, c.disk_key, key_value_text(s, c.disk_key),
                     fmt::format("the full fields need about {} of disk (before compression); the limit is {} "
                                 "(raise limits.disk_GiB if you mean it, or a larger output.field_interval_ms)",
                                 size_text(c.disk_bytes), size_text(limit_disk)));
  const char* unit = kind == RunKind::point ? "integrator calls" : "time steps";
  if (c.steps > lim.steps)
    throw InputError(s.source, c.steps_key, key_value_text(s, c.steps_key),
                     fmt::format("needs about {:.3g} {}; the limit is {:.3g} (raise limits.steps if you mean it)",
                                 c.steps, unit, lim.steps));
  // Cells x steps past the limit: blame the resolution unless something else drives the steps.
  const std::string work_key = c.steps_key == "output.end_time_ms" ? "rod.cells" : c.steps_key;
  if (c.cell_steps > lim.cell_steps)
    throw InputError(s.source, work_key, key_value_text(s, work_key),
                     fmt::format("needs about {:.3g} cell updates ({:.3g} {}); the limit is {:.3g} "
                                 "(raise limits.cell_steps if you mean it)",
                                 c.cell_steps, c.steps, unit, lim.cell_steps));
}

}  // namespace smawave::io
