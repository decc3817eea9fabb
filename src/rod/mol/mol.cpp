// run_mol: the method-of-lines rod (issue [mol]). The semi-discretisation is in rod_system.*,
// the integrators in steppers.*, the cell-block linear solve in block_solver.*; this file owns
// the time loop: loading segments (a restart at every breakpoint of the history), dense output
// at the x-t, gauge and profile times, the energy audit and the statistics.
//
// Sample run: smawave run cases/fig10.toml --set solver.rod=mol --set solver.mol_integrator=imex
#include "smawave/rod/mol.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "../field_buffers.hpp"
#include "rod_system.hpp"
#include "smawave/core/clock.hpp"
#include "smawave/core/error.hpp"
#include "smawave/core/units.hpp"
#include "fast_nvector.hpp"
#include "ssp.hpp"
#include "steppers.hpp"

namespace smawave {

const std::vector<std::string>& mol_integrator_names() {
  static const std::vector<std::string> names{"erk", "imex", "mri", "bdf", "ssp", "split", "local"};
  return names;
}

namespace {

struct Event {
  double t = 0.0;
  bool xt = false, gauge = false;
  int profile = -1;  // index into profile_times
  bool field = false;  // a full-field snapshot (output.fields)
};

// field_dt: time between full-field snapshots (0: none).
std::vector<Event> schedule(const Scene& s, double field_dt) {
  const double T = s.output.end_time;
  const double dxt = s.output.xt_interval > 0.0 ? s.output.xt_interval : T / 300.0;
  const double dg = std::min(dxt, T / 1000.0);
  std::vector<Event> ev;
  const auto nxt = static_cast<long>(std::floor(T / dxt * (1.0 + 1e-12)));
  for (long k = 0; k <= nxt; ++k) ev.push_back({static_cast<double>(k) * dxt, true, false, -1});
  if (!s.output.gauges.empty()) {
    const auto ng = static_cast<long>(std::floor(T / dg * (1.0 + 1e-12)));
    for (long k = 0; k <= ng; ++k) ev.push_back({static_cast<double>(k) * dg, false, true, -1});
  }
  // Profile times lie in [0, end_time] (checked at load, output.profile_times_ms).
  for (std::size_t p = 0; p < s.output.profile_times.size(); ++p)
    ev.push_back({std::min(s.output.profile_times[p], T), false, false, static_cast<int>(p)});
  if (field_dt > 0.0) {
    // Snapshot times: 0 and every field_dt; every CFL step (field_interval 0) adds the profile
    // times, so that the series holds the profiles' states. A snapshot within round-off of a
    // profile takes the profile's exact time and comes after it (the stable sort), so that the
    // profile is stepped to as it is without fields.
    std::vector<double> tf{0.0};
    for (double t : FieldSchedule(field_dt, T).times()) tf.push_back(t);
    if (!(s.output.field_interval > 0.0))
      for (double tp : s.output.profile_times) tf.push_back(std::min(tp, T));
    for (double& t : tf)
      for (double tp : s.output.profile_times)
        if (std::abs(t - tp) <= 1e-9 * T) t = std::min(tp, T);
    std::sort(tf.begin(), tf.end());
    tf.erase(std::unique(tf.begin(), tf.end()), tf.end());
    for (double t : tf) ev.push_back({t, false, false, -1, true});
  }
  std::stable_sort(ev.begin(), ev.end(), [](const Event& a, const Event& b) { return a.t < b.t; });
  return ev;
}

// Linear interpolation of a cell-centred field at x (clamped at the end centres).
double at_x(const std::vector<double>& xc, const std::vector<double>& f, double x) {
  if (x <= xc.front()) return f.front();
  if (x >= xc.back()) return f.back();
  const double dx = xc[1] - xc[0];
  const double u = (x - xc.front()) / dx;
  const auto i = std::min(static_cast<std::size_t>(u), xc.size() - 2);
  const double w = u - static_cast<double>(i);
  return (1.0 - w) * f[i] + w * f[i + 1];
}

}  // namespace

RodResult run_mol(const Scene& scene, FieldSink* field_sink) {
  // The options are checked at load (io::load_case: solver.mol_integrator among
  // mol_integrator_names(), output.end_time_ms positive, rod.* by RodSystem's needs).
  const std::string& integ = scene.solver.mol_integrator;
  const RunClock clock;

  mol::RodSystem sys(scene);
  const auto& lay = sys.layout();
  const sundials::Context ctx = sundials::make_context("mol");
  const sundials::NVector y = mol::fast_vector(lay.size(), ctx.get());
  std::fill(y.data(), y.data() + lay.size(), 0.0);
  auto stepper = mol::make_stepper(integ, sys, ctx.get(), y);

  RodResult res;
  res.solver = "mol";
  res.method = integ + "/" + sys.method_tag();
  const int N = lay.cells;
  const double dx = sys.dx();
  std::vector<double> xc(static_cast<std::size_t>(N));
  for (int i = 0; i < N; ++i) xc[i] = (i + 0.5) * dx;

  // x-t field: every cell up to 400 cells (output.xt_columns), else every stride-th cell.
  const int columns = scene.output.xt_columns > 0 ? scene.output.xt_columns : 400;
  const int stride = std::max(1, (N + columns - 1) / columns);
  std::vector<int> xt_cells;
  for (int i = stride / 2; i < N; i += stride) xt_cells.push_back(i);
  for (int i : xt_cells) res.xt.x.push_back(xc[i]);
  for (double xg : scene.output.gauges) {
    GaugeSeries g;
    g.x = xg;
    res.gauges.push_back(g);
  }
  res.profiles.resize(scene.output.profile_times.size());

  std::vector<double> sig(static_cast<std::size_t>(N)), vel(sig.size()), eps(sig.size());
  auto read_fields = [&](double t) {
    const double* yd = y.data();
    for (int i = 0; i < N; ++i) {
      sig[i] = sys.stress(yd, i);
      vel[i] = sys.velocity(yd, i);
      eps[i] = sys.strain(yd, i);
      if (!std::isfinite(sig[i]) || !std::isfinite(vel[i]) || !std::isfinite(eps[i]))
        throw SolverError("mol-" + integ, "output", 0, "NON_FINITE", t,
                          "non-finite state in cell " + std::to_string(i));
    }
  };
  // Full fields (output.fields): at every field_interval, or every CFL step when it is 0.
  const double T = scene.output.end_time;
  const double field_dt = !field_sink ? 0.0
                          : scene.output.field_interval > 0.0 ? scene.output.field_interval
                                                              : sys.stable_step();
  const std::vector<Event> events = schedule(scene, field_dt);
  rod::FieldBuffers fields(field_sink, "mol", "cell", static_cast<std::size_t>(N), false,
                           field_dt > 0.0 ? static_cast<std::size_t>(T / field_dt) + 1 : 0);
  auto record = [&](const Event& e) {
    read_fields(e.t);
    const double* yd = y.data();
    if (e.field) {
      // The relaxation sees the nominal strain rate's thresholds (rod_system.cpp); so does stage.
      for (int i = 0; i < N; ++i)
        fields.set(static_cast<std::size_t>(i), sig[i], vel[i], eps[i], sys.cell_state(yd, i), &sys.model(), 0.0);
      fields.emit(e.t, xc);
    }
    if (e.xt) {
      res.xt.t.push_back(e.t);
      for (int i : xt_cells) res.xt.stress.push_back(sig[i]);
      EnergyRecord r;
      r.t = e.t;
      r.external_work = yd[lay.iW()];
      r.kinetic = sys.kinetic(yd);
      r.stored = sys.stored(yd);
      if (lay.inelastic()) {
        r.dissipated = yd[lay.iW() + 1];
        r.hypoelastic = yd[lay.iW() + 2];
      }
      const double bal = r.external_work - r.kinetic - r.stored - r.dissipated - r.hypoelastic;
      r.balance_error = bal / std::max(std::abs(r.external_work), 1e-300);
      if (r.external_work == 0.0) r.balance_error = 0.0;
      res.energy.push_back(r);
    }
    if (e.gauge) {
      for (auto& g : res.gauges) {
        g.t.push_back(e.t);
        g.stress.push_back(at_x(xc, sig, g.x));
        g.velocity.push_back(at_x(xc, vel, g.x));
      }
    }
    if (e.profile >= 0) {
      Profile& p = res.profiles[static_cast<std::size_t>(e.profile)];
      p.t = scene.output.profile_times[static_cast<std::size_t>(e.profile)];
      const int np = scene.output.profile_points;
      if (np <= 0) {
        p.x = xc; p.stress = sig; p.velocity = vel; p.strain = eps;
      } else {
        for (int k = 0; k < np; ++k) {
          const double x = np == 1 ? 0.5 * scene.rod.length
                                   : scene.rod.length * k / (np - 1.0);
          p.x.push_back(x);
          p.stress.push_back(at_x(xc, sig, x));
          p.velocity.push_back(at_x(xc, vel, x));
          p.strain.push_back(at_x(xc, eps, x));
        }
      }
    }
  };

  // Loading segments: restart the integrator at every breakpoint inside (0, T).
  std::vector<double> seg_ends;
  for (double b : scene.loading.history.breakpoints())
    if (b > 1e-12 * T && b < T * (1.0 - 1e-12)) seg_ends.push_back(b);
  seg_ends.push_back(T);
  std::sort(seg_ends.begin(), seg_ends.end());
  seg_ends.erase(std::unique(seg_ends.begin(), seg_ends.end()), seg_ends.end());

  std::size_t seg = 0;
  double seg_begin = 0.0, t = 0.0;
  sys.set_segment(seg_begin, seg_ends[0]);
  const double tiny = 1e-12 * T;
  for (const Event& e : events) {
    while (e.t > seg_ends[seg] + tiny) {
      if (t < seg_ends[seg]) stepper->evolve(seg_ends[seg], seg_ends[seg], y);
      t = seg_begin = seg_ends[seg];
      ++seg;
      sys.set_segment(seg_begin, seg_ends[seg]);
      stepper->reset(t, y);
    }
    if (e.t > t + tiny) {
      // A profile must be exact: an interpolating (fixed-step) integrator stops on it.
      const double stop = e.profile >= 0 && stepper->interpolates() ? std::min(e.t, seg_ends[seg]) : seg_ends[seg];
      stepper->evolve(std::min(e.t, seg_ends[seg]), stop, y);
      t = e.t;
    }
    record(e);
  }

  fields.end();
  stepper->stats(res.stats);
  res.sundials_stats_table = stepper->print_stats(false);
  res.sundials_stats_csv = stepper->print_stats(true);
  // cpu_s is thread CPU time in every solver (wall_s the wall time).
  const double cpu = clock.write(res.stats);
  res.stats["cells"] = N;
  res.stats["unknowns"] = static_cast<double>(lay.size());
  res.stats["unknowns_per_cell"] = lay.per_cell;
  res.stats["cell_updates"] = static_cast<double>(sys.wave_evals + sys.relax_evals);
  res.stats["cell_updates_per_s"] = res.stats["cell_updates"] / std::max(cpu, 1e-9);
  res.stats["stable_step_s"] = sys.stable_step();
  res.stats["dx_m"] = dx;
  res.stats["segments"] = static_cast<double>(seg_ends.size());

  // Validity remark: the model has no reverse transformation.
  const auto& vals = scene.loading.history.values();
  double peak = 0.0;
  bool unloads = false;
  for (double v : vals) {
    if (std::abs(v) < peak * (1.0 - 1e-9)) unloads = true;
    peak = std::max(peak, std::abs(v));
  }
  if (unloads && scene.physics.transformation)
    res.notes.push_back("the load decreases: the model has no reverse transformation on unloading");
  // split's known error (docs/mol.md, "split on flowing material"): between two relaxations the
  // wave step loads a flowing cell with its elastic modulus, which smears and speeds up the
  // transformation and plastic fronts when the step is the CFL step, at Table 2's stiffness and
  // below; solver.mol_split_cfl (0.1 by default) limits the step while cells flow.
  const double split_cfl = scene.solver.mol_split_cfl;
  const double ssp_cfl =
      mol::ssp_table(mol::resolve_ssp_table(scene.solver)).ssp_coefficient * scene.rod.cfl;
  if (integ == "split" && lay.inelastic() && !(split_cfl > 0.0 && split_cfl < ssp_cfl))
    res.notes.push_back("split: the fronts of a flowing material run fast at the CFL step (the wave step "
                        "loads flowing cells elastically between relaxations: +8.6 % on "
                        "cases/stiff_mol.toml, docs/mol.md); solver.mol_split_cfl = 0.1 (the default) "
                        "or mol_integrator = \"local\" does not");
  return res;
}

}  // namespace smawave
