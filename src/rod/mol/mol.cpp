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
#include "smawave/core/sampling.hpp"
#include "smawave/core/error.hpp"
#include "smawave/core/units.hpp"
#include "fast_nvector.hpp"
#include "ssp.hpp"
#include "steppers.hpp"

namespace smawave {

namespace {

struct Event {
  double t = 0.0;
  bool xt = false, gauge = false;
  int profile = -1;  // index into profile_times
  bool field = false;  // a full-field snapshot (output.fields)
};

// The full-field snapshot times for field_dt > 0: 0 and every field_dt; every CFL step
// (field_interval 0) adds the profile times, so that the series holds the profiles' states. A
// snapshot within round-off of a profile takes the profile's exact time and comes after it (the
// stable sort in schedule()), so that the profile is stepped to as it is without fields.
std::vector<double> field_times(const Scene& s, double field_dt) {
  const double T = s.output.end_time;
  std::vector<double> tf{0.0};
  for (double t : FieldSchedule(field_dt, T).times()) tf.push_back(t);
  if (!(s.output.field_interval > 0.0))
    for (double tp : s.output.profile_times) tf.push_back(std::min(tp, T));
  for (double& t : tf)
    for (double tp : s.output.profile_times)
      if (std::abs(t - tp) <= 1e-9 * T) t = std::min(tp, T);
  std::sort(tf.begin(), tf.end());
  tf.erase(std::unique(tf.begin(), tf.end()), tf.end());
  return tf;
}

// Every output time in order: x-t and gauges on the sampling rule (core/sampling.hpp), the
// profiles, and the full fields. field_dt: time between full-field snapshots (0: none).
std::vector<Event> schedule(const Scene& s, double field_dt) {
  const double T = s.output.end_time;
  const double dxt = xt_interval(s.output.xt_interval, T);
  std::vector<Event> ev;
  for (double t : uniform_times(dxt, T)) ev.push_back({t, true, false, -1});
  if (!s.output.gauges.empty())
    for (double t : uniform_times(gauge_interval(dxt, T), T)) ev.push_back({t, false, true, -1});
  // Profile times lie in [0, end_time] (checked at load, output.profile_times_ms).
  for (std::size_t p = 0; p < s.output.profile_times.size(); ++p)
    ev.push_back({std::min(s.output.profile_times[p], T), false, false, static_cast<int>(p)});
  if (field_dt > 0.0)
    for (double t : field_times(s, field_dt)) ev.push_back({t, false, false, -1, true});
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

// Loading segments: the breakpoints of the history inside (0, T), then T.
std::vector<double> segment_ends(const Scene& s) {
  const double T = s.output.end_time;
  std::vector<double> seg_ends;
  for (double b : s.loading.history.breakpoints())
    if (b > 1e-12 * T && b < T * (1.0 - 1e-12)) seg_ends.push_back(b);
  seg_ends.push_back(T);
  std::sort(seg_ends.begin(), seg_ends.end());
  seg_ends.erase(std::unique(seg_ends.begin(), seg_ends.end()), seg_ends.end());
  return seg_ends;
}

// The outputs of one MOL run, filled at each Event from the state y (cell values, x-t field,
// energies, gauges, profiles, full fields).
class Recorder {
 public:
  Recorder(const Scene& scene, const mol::RodSystem& sys, N_Vector y, RodResult& res, rod::FieldBuffers& fields)
      : scene_(scene), sys_(sys), lay_(sys.layout()), y_(y), res_(res), fields_(fields) {
    const int N = lay_.cells;
    xc_.resize(static_cast<std::size_t>(N));
    for (int i = 0; i < N; ++i) xc_[i] = (i + 0.5) * sys.dx();
    // x-t field: every cell up to 400 cells (output.xt_columns), else every stride-th cell.
    const int columns = scene.output.xt_columns > 0 ? scene.output.xt_columns : 400;
    const int stride = std::max(1, (N + columns - 1) / columns);
    for (int i = stride / 2; i < N; i += stride) xt_cells_.push_back(i);
    for (int i : xt_cells_) res.xt.x.push_back(xc_[i]);
    for (double xg : scene.output.gauges) {
      GaugeSeries g;
      g.x = xg;
      res.gauges.push_back(g);
    }
    res.profiles.resize(scene.output.profile_times.size());
    sig_.resize(xc_.size());
    vel_.resize(xc_.size());
    eps_.resize(xc_.size());
  }
  const std::vector<double>& centres() const noexcept { return xc_; }

  void record(const Event& e) {
    read_fields(e.t);
    const double* yd = N_VGetArrayPointer(y_);
    if (e.field) {
      // The relaxation sees the nominal strain rate's thresholds (rod_system.cpp); so does stage.
      for (int i = 0; i < lay_.cells; ++i)
        fields_.set(static_cast<std::size_t>(i), sig_[i], vel_[i], eps_[i], sys_.cell_state(yd, i), &sys_.model(), 0.0);
      fields_.emit(e.t, xc_);
    }
    if (e.xt) {
      res_.xt.t.push_back(e.t);
      for (int i : xt_cells_) res_.xt.stress.push_back(sig_[i]);
      res_.energy.push_back(energy(e.t, yd));
    }
    if (e.gauge) {
      for (auto& g : res_.gauges) {
        g.t.push_back(e.t);
        g.stress.push_back(at_x(xc_, sig_, g.x));
        g.velocity.push_back(at_x(xc_, vel_, g.x));
      }
    }
    if (e.profile >= 0) profile(static_cast<std::size_t>(e.profile));
  }

 private:
  void read_fields(double t) {
    const double* yd = N_VGetArrayPointer(y_);
    for (int i = 0; i < lay_.cells; ++i) {
      sig_[i] = sys_.stress(yd, i);
      vel_[i] = sys_.velocity(yd, i);
      eps_[i] = sys_.strain(yd, i);
      if (!std::isfinite(sig_[i]) || !std::isfinite(vel_[i]) || !std::isfinite(eps_[i]))
        throw SolverError("mol-" + name_of(scene_.solver.mol_integrator), "output", 0, "NON_FINITE", t,
                          "non-finite state in cell " + std::to_string(i));
    }
  }
  EnergyRecord energy(double t, const double* yd) const {
    EnergyRecord r;
    r.t = t;
    r.external_work = yd[lay_.iW()];
    r.kinetic = sys_.kinetic(yd);
    r.stored = sys_.stored(yd);
    if (lay_.inelastic()) {
      r.dissipated = yd[lay_.iW() + 1];
      r.hypoelastic = yd[lay_.iW() + 2];
    }
    const double bal = r.external_work - r.kinetic - r.stored - r.dissipated - r.hypoelastic;
    r.balance_error = bal / std::max(std::abs(r.external_work), 1e-300);
    if (r.external_work == 0.0) r.balance_error = 0.0;
    return r;
  }
  void profile(std::size_t k) {
    Profile& p = res_.profiles[k];
    p.t = scene_.output.profile_times[k];
    const int np = scene_.output.profile_points;
    if (np <= 0) {
      p.x = xc_; p.stress = sig_; p.velocity = vel_; p.strain = eps_;
      return;
    }
    for (int j = 0; j < np; ++j) {
      const double x = np == 1 ? 0.5 * scene_.rod.length : scene_.rod.length * j / (np - 1.0);
      p.x.push_back(x);
      p.stress.push_back(at_x(xc_, sig_, x));
      p.velocity.push_back(at_x(xc_, vel_, x));
      p.strain.push_back(at_x(xc_, eps_, x));
    }
  }

  const Scene& scene_;
  const mol::RodSystem& sys_;
  const mol::Layout& lay_;
  N_Vector y_;
  RodResult& res_;
  rod::FieldBuffers& fields_;
  std::vector<double> xc_;
  std::vector<int> xt_cells_;
  std::vector<double> sig_, vel_, eps_;
};

// The time loop: the integrator restarts at every segment end (a breakpoint of the history) and
// stops at every event, where the recorder samples the state.
void step_through(const std::vector<Event>& events, const std::vector<double>& seg_ends, double T,
                  mol::RodSystem& sys, mol::Stepper& stepper, N_Vector y, Recorder& rec) {
  std::size_t seg = 0;
  double seg_begin = 0.0, t = 0.0;
  sys.set_segment(seg_begin, seg_ends[0]);
  const double tiny = 1e-12 * T;
  for (const Event& e : events) {
    while (e.t > seg_ends[seg] + tiny) {
      if (t < seg_ends[seg]) stepper.evolve(seg_ends[seg], seg_ends[seg], y);
      t = seg_begin = seg_ends[seg];
      ++seg;
      sys.set_segment(seg_begin, seg_ends[seg]);
      stepper.reset(t, y);
    }
    if (e.t > t + tiny) {
      // A profile must be exact: an interpolating (fixed-step) integrator stops on it.
      const double stop = e.profile >= 0 && stepper.interpolates() ? std::min(e.t, seg_ends[seg]) : seg_ends[seg];
      stepper.evolve(std::min(e.t, seg_ends[seg]), stop, y);
      t = e.t;
    }
    rec.record(e);
  }
}

// Validity remarks: the model has no reverse transformation; split's known error at the CFL step.
void validity_notes(const Scene& scene, const mol::Layout& lay, RodResult& res) {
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
  // The note is for a step above the default limit: a short SSP step (a small rod.cfl) needs none.
  constexpr double kSplitAccurateCfl = 0.1;  // the default solver.mol_split_cfl (docs/mol.md)
  if (scene.solver.mol_integrator == MolIntegrator::split && lay.inelastic() &&
      mol::split_cfl_limit(scene) == 0.0 && mol::split_flow_cfl(scene) > kSplitAccurateCfl)
    res.notes.push_back("split: the fronts of a flowing material run fast at the CFL step (the wave step "
                        "loads flowing cells elastically between relaxations: +8.6 % on "
                        "cases/stiff_mol.toml, docs/mol.md); solver.mol_split_cfl = 0.1 (the default) "
                        "or mol_integrator = \"local\" does not");
}

}  // namespace

RodResult run_mol(const Scene& scene, FieldSink* field_sink) {
  // The options are checked at load (config::load_case: solver.mol_integrator through its
  // registry, output.end_time_ms positive, rod.* by RodSystem's needs).
  const std::string integ = name_of(scene.solver.mol_integrator);
  const RunClock clock;

  mol::RodSystem sys(scene);
  const auto& lay = sys.layout();
  const sundials::Context ctx = sundials::make_context("mol");
  const sundials::NVector y = mol::fast_vector(lay.size(), ctx.get());
  std::fill(y.data(), y.data() + lay.size(), 0.0);
  auto stepper = mol::make_stepper(scene.solver.mol_integrator, sys, ctx.get(), y);

  RodResult res;
  res.solver = "mol";
  res.method = integ + "/" + sys.method_tag();
  // Full fields (output.fields): at every field_interval, or every CFL step when it is 0.
  const double T = scene.output.end_time;
  const double field_dt = !field_sink ? 0.0
                          : scene.output.field_interval > 0.0 ? scene.output.field_interval
                                                              : sys.stable_step();
  const std::vector<Event> events = schedule(scene, field_dt);
  rod::FieldBuffers fields(field_sink, "mol", "cell", static_cast<std::size_t>(lay.cells), false,
                           field_dt > 0.0 ? static_cast<std::size_t>(T / field_dt) + 1 : 0);
  Recorder rec(scene, sys, y, res, fields);
  const std::vector<double> seg_ends = segment_ends(scene);
  step_through(events, seg_ends, T, sys, *stepper, y, rec);

  fields.end();
  stepper->stats(res.stats);
  res.sundials_stats_table = stepper->print_stats(false);
  res.sundials_stats_csv = stepper->print_stats(true);
  // cpu_s is thread CPU time in every solver (wall_s the wall time).
  const double cpu = clock.write(res.stats);
  res.stats["cells"] = lay.cells;
  res.stats["unknowns"] = static_cast<double>(lay.size());
  res.stats["unknowns_per_cell"] = lay.per_cell;
  res.stats["cell_updates"] = static_cast<double>(sys.wave_evals + sys.relax_evals);
  res.stats["cell_updates_per_s"] = res.stats["cell_updates"] / std::max(cpu, 1e-9);
  res.stats["stable_step_s"] = sys.stable_step();
  res.stats["dx_m"] = sys.dx();
  res.stats["segments"] = static_cast<double>(seg_ends.size());
  validity_notes(scene, lay, res);
  return res;
}

}  // namespace smawave
