// The material point method rod (paper section 2.6, eqs. 47-62); docs/mpm.md.
//
// run_mpm(scene): a rod of length L, fixed at x = 0 and loaded at x = L by a traction or a
// velocity history, discretised by scene.rod.cells background cells and particles_per_cell
// material points per cell; explicit steps in the USL, USF or MUSL order (kernel.hpp) with
// linear, GIMP or quadratic B-spline shape functions (shape.hpp); the stress of each point from
// the point integrator chosen by name (or an inlined Hooke law when the scene is elastic).
// Sample: `smawave run cases/fig10.toml` with [solver] rod = "mpm".
#include "smawave/rod/mpm.hpp"

#include <fmt/format.h>

#include <time.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <string>

#include "../field_buffers.hpp"
#include "cell_mix.hpp"
#include "kernel.hpp"
#include "laws.hpp"
#include "smawave/core/clock.hpp"
#include "smawave/core/error.hpp"
#include "smawave/core/progress.hpp"
#include "smawave/core/sampling.hpp"
#include "smawave/core/units.hpp"
#include "smawave/material/model.hpp"
#include "smawave/point/integrator.hpp"
#include "smawave/rod/registry.hpp"

namespace smawave {
namespace {

using mpm::HookeLaw;
using mpm::Particles;
using mpm::PointLaw;


// The case load (src/config) checks every option of the MPM rod under its key and unit; what
// is left here are the invariants the arithmetic below relies on, as programming-error checks (a
// scene built in code that skipped the load).
void require_checked(const Scene& s) {
  const auto& r = s.rod;
  const bool ok = r.length > 0.0 && r.density > 0.0 && r.area > 0.0 && r.cells >= 1 &&
                  r.particles_per_cell >= 1 && r.particles_per_cell <= 16 && r.cfl > 0.0 &&
                  s.solver.mpm_traction_layers >= 1 && s.solver.mpm_traction_layers <= r.cells &&
                  (s.solver.mpm_shape != MpmShape::gimp || r.particles_per_cell >= 2) && s.output.end_time > 0.0 &&
                  !s.loading.history.empty();
  if (!ok) throw InternalError("run_mpm: the scene's rod, solver or loading was not checked (io::load_case checks them)");
}

// Linear interpolation of a particle field at reference position X (particles are ordered by
// their reference positions X_p = (p + 1/2) dX; outside them the end values are held).
struct ParticleSampler {
  double dX = 1.0;
  std::size_t n = 0;
  double operator()(const std::vector<double>& f, double X) const {
    if (n == 1) return f[0];
    double s = X / dX - 0.5;
    if (s <= 0.0) return f[0];
    if (s >= static_cast<double>(n - 1)) return f[n - 1];
    const std::size_t k = static_cast<std::size_t>(s);
    const double w = s - static_cast<double>(k);
    return (1.0 - w) * f[k] + w * f[k + 1];
  }
};

// Collects the outputs: profiles, gauges, the x-t field and the energy records.
class Recorder {
 public:
  Recorder(const Scene& s, const Particles& P) : s_(s), P_(P) {
    smp_.n = P.size();
    smp_.dX = s.rod.length / static_cast<double>(P.size());
    for (double x : s.output.gauges) {
      GaugeSeries g;
      g.x = x;
      gauges_.push_back(std::move(g));
    }
    // output.xt_columns (0: at most 400), at most one per particle (then X_j = X_p exactly).
    const std::size_t nx = s.output.xt_columns > 0
                               ? std::min(static_cast<std::size_t>(s.output.xt_columns), P.size())
                               : static_cast<std::size_t>(std::min(s.rod.cells, 400));
    xt_.x.resize(nx);
    for (std::size_t j = 0; j < nx; ++j)
      xt_.x[j] = (static_cast<double>(j) + 0.5) * s.rod.length / static_cast<double>(nx);
  }

  void gauge(double t) {
    for (auto& g : gauges_) {
      g.t.push_back(t);
      g.stress.push_back(smp_(P_.sigma, g.x));
      g.velocity.push_back(smp_(P_.v, g.x));
    }
  }

  void xt(double t) {
    xt_.t.push_back(t);
    for (double x : xt_.x) xt_.stress.push_back(smp_(P_.sigma, x));
  }

  void profile(double t) {
    Profile pr;
    pr.t = t;
    const int np = s_.output.profile_points;
    if (np <= 0) {
      pr.x = P_.X;
      pr.stress = P_.sigma;
      pr.velocity = P_.v;
      pr.strain = P_.eps;
    } else {
      for (int j = 0; j < np; ++j) {
        const double x = np == 1 ? 0.0 : s_.rod.length * j / (np - 1);
        pr.x.push_back(x);
        pr.stress.push_back(smp_(P_.sigma, x));
        pr.velocity.push_back(smp_(P_.v, x));
        pr.strain.push_back(smp_(P_.eps, x));
      }
    }
    profiles_.push_back(std::move(pr));
  }

  const Scene& s_;
  const Particles& P_;
  ParticleSampler smp_;
  std::vector<GaugeSeries> gauges_;
  XTField xt_;
  std::vector<Profile> profiles_;
  std::vector<EnergyRecord> energy_;
};

// Event times: outputs and the history's kinks, which the steps land on exactly.
std::vector<double> event_times(const Scene& s, const std::vector<double>& xt) {
  const double T = s.output.end_time;
  std::vector<double> ev(xt);
  for (double t : s.output.profile_times)
    if (t > 0.0 && t < T) ev.push_back(t);
  for (double t : s.loading.history.breakpoints())
    if (t > 0.0 && t < T) ev.push_back(t);
  ev.push_back(T);
  std::sort(ev.begin(), ev.end());
  std::vector<double> out;
  for (double t : ev)
    if (out.empty() || t - out.back() > 1e-12 * T) out.push_back(t);
  out.back() = T;
  return out;
}

// Time step: CFL on the stiffest modulus (and the particle speed).
// With an artificial viscosity the limit shrinks to h / (C (sqrt(1 + a^2) + a)), a = c_L
// (+ c_E, which some particles carry, + the quadratic term, bounded here by c_Q times the
// largest strain-rate scale seen).
struct StepRule {
  double h, rho, cL, cQ, cE, cfl;
  bool smooth;              // Shape::smooth
  double rate_scale = 0.0;  // 1/s, largest |dv/dx| of the last step (quadratic viscosity)
  double limit(double E, double vmax, double extra) const {
    const double a = cL + extra + cQ * h * rate_scale / units::bar_speed(E, rho);
    return h / (units::bar_speed(E, rho) * (std::sqrt(1.0 + a * a) + a) + vmax);
  }
  double stable(double E, double vmax) const { return limit(E, vmax, cE); }
  // The automatic step: rod.cfl times the limit with c_L, but never above 0.9 of the limit with
  // c_L + c_E. For smooth shapes the CFL margin covers c_E (docs/mpm.md, "Time step": at the
  // default rod.cfl = 0.5 the step is the one without c_E, and Fig. 10 and the suite give the
  // same numbers); linear hats went unstable that way and keep rod.cfl times the full limit.
  double automatic(double E, double vmax) const {
    if (!smooth) return cfl * stable(E, vmax);
    return std::min(cfl * limit(E, vmax, 0.0), 0.9 * stable(E, vmax));
  }
};

// One MPM run of a scene with one constitutive law: the time loop over the event times (outputs
// and kinks of the history), the outputs (Recorder, full fields, energies) and the statistics.
template <class Shape, class Law>
class MpmRun {
 public:
  MpmRun(const Scene& s, Particles& P, mpm::Grid& G, Law& law, double E_stiff,
         const std::function<double()>& stored, const std::function<double()>& E_current, FieldSink* field_sink)
      : s_(s), P_(P), G_(G), law_(law), stored_(stored), E_current_(E_current),
        kernel_(P, G, s.solver.mpm_update, s.solver.mpm_traction,
                s.rod.length - s.solver.mpm_traction_layers * G.h, s.solver.mpm_strain == MpmStrain::reference),
        rule_{G.h, s.rod.density, s.solver.mpm_viscosity_linear, s.solver.mpm_viscosity_quadratic,
              mpm_extra_viscosity(s.solver), s.rod.cfl, Shape::smooth},
        T_(s.output.end_time),
        xts_(after_zero(uniform_times(xt_interval(s.output.xt_interval, T_), T_))),
        events_(event_times(s, xts_)),
        dt_stable0_(rule_.stable(E_stiff, 0.0)),
        dt_user_(checked_user_dt(s, dt_stable0_)),
        dt_nominal_(dt_user_ > 0.0 ? dt_user_ : rule_.automatic(E_stiff, 0.0)),
        steps_est_(static_cast<long>(std::ceil(T_ / dt_nominal_)) + 1),
        rec_(s, P),
        field_due_(s.output.field_interval, T_),
        fields_(field_sink, "mpm", "particle", P.size(), true,
                field_due_.every_step() ? static_cast<std::size_t>(steps_est_) + events_.size()
                                        : field_due_.times().size() + 1) {
    kernel_.set_pic_fraction(s.solver.mpm_pic);
    // Only where rest is a fixed point of the law (a point at zero stress and strain rate that
    // stays elastic): a material whose thresholds put it past a flow at rest would move there.
    bool rest_is_still = true;
    if constexpr (requires { law.rest_is_still(); }) rest_is_still = law.rest_is_still();
    kernel_.set_skip_rest(s.solver.mpm_skip_rest && rest_is_still);
    // None on a purely elastic scene: nothing there splits neighbouring particles (the loader
    // refuses the key there; a Scene built in code keeps the struct's default).
    kernel_.set_hourglass(s.physics.elastic() ? 0.0 : s.solver.mpm_hourglass);
    kernel_.set_threads(s.solver.threads);
    kernel_.set_viscosity(rule_.cL, rule_.cQ, units::bar_speed(E_stiff, s.rod.density), s.solver.mpm_viscosity_extrema,
                          s.solver.mpm_viscosity_martensite);
    for (double t : s.output.profile_times)
      if (t >= 0.0 && t <= T_ * (1.0 + 1e-12)) prof_t_.push_back(std::min(t, T_));
    std::sort(prof_t_.begin(), prof_t_.end());
  }

  RodResult run(RodResult res) {
    const RunClock clock;
    start();
    const long gauge_every = std::max(1L, steps_est_ / 20000);
    const double step_budget =
        s_.limits.budget_factor * static_cast<double>(steps_est_ + static_cast<long>(events_.size()));
    while (next_ev_ < events_.size()) {
      const bool hit = step_once(step_budget);
      if (hit) {
        on_event();
      } else if (steps_ % gauge_every == 0) {
        rec_.gauge(t_);
      }
    }
    // Non-finite values anywhere in the final state are a solver failure, never output.
    for (std::size_t p = 0; p < P_.size(); ++p)
      if (!std::isfinite(P_.sigma[p]) || !std::isfinite(P_.v[p]))
        throw SolverError("mpm", "step", 0, "NON_FINITE", t_, "a particle's state is not finite");
    if (rec_.energy_.empty() || rec_.energy_.back().t < T_) energy(T_);
    fields_.end();
    // cpu_s: the thread CPU time of this thread and of the kernel's other threads; wall_s.
    const double cpu = clock.write(res.stats) + kernel_.worker_cpu();
    res.stats["cpu_s"] = cpu;
    if (kernel_.threads() > 1) res.stats["threads"] = kernel_.threads();
    res.profiles = std::move(rec_.profiles_);
    res.gauges = std::move(rec_.gauges_);
    res.xt = std::move(rec_.xt_);
    res.energy = std::move(rec_.energy_);
    write_stats(res.stats, cpu);
    return res;
  }

 private:
  static std::vector<double> after_zero(std::vector<double> v) { return {v.begin() + 1, v.end()}; }
  // solver.dt_us above the stable step of the material is refused (before any output starts):
  // the limit depends on the moduli, the density and the viscosities, so the load cannot check it.
  static double checked_user_dt(const Scene& s, double dt_stable0) {
    const double dt_user = s.solver.dt;
    if (dt_user > 0.0 && dt_user > dt_stable0 * (1.0 + 1e-9) && !s.solver.force_dt)
      throw InputError(s.source, "solver.dt_us", std::to_string(units::s_to_ms(dt_user) * 1e3),
                       "above the stable step h / C = " + std::to_string(units::s_to_ms(dt_stable0) * 1e3) +
                           " us (set solver.force_dt to study it)");
    return dt_user;
  }

  // The outputs at t = 0.
  void start() {
    rec_.gauge(0.0);
    rec_.xt(0.0);
    if (fields_.active()) snapshot(0.0);
    while (next_prof_ < prof_t_.size() && prof_t_[next_prof_] <= 0.0) {
      rec_.profile(0.0);
      energy(0.0);
      ++next_prof_;
    }
  }

  // One step, up to the next event time; true when it lands on it.
  bool step_once(double step_budget) {
    const double t_ev = events_[next_ev_];
    const double dt_stab = rule_.stable(E_current_(), vmax_);
    double dt = dt_user_ > 0.0 ? dt_user_ : rule_.automatic(E_current_(), vmax_);
    if (dt > dt_stab * (1.0 + 1e-9) && !s_.solver.force_dt)
      throw SolverError("mpm", "cfl", 0, "STEP_ABOVE_STABLE_LIMIT", t_,
                        "solver.dt_us exceeds h / (C + |v|max) during the run");
    bool hit = false;
    if (t_ + dt >= t_ev - 1e-9 * dt) {
      dt = t_ev - t_;
      hit = true;
    }
    const History& hist = s_.loading.history;
    mpm::EndLoad load;
    load.velocity = s_.loading.kind == LoadKind::velocity;
    if (load.velocity) {
      load.v_start = hist.value(t_);
      load.v_end = hist.value(t_ + dt);
    } else {
      load.force = hist.value(t_ + 0.5 * dt) * s_.rod.area;
    }
    const mpm::StepReport r = kernel_.step(t_, dt, load, law_);
    W_ += r.work;
    vmax_ = r.v_max;
    if (rule_.cQ > 0.0) rule_.rate_scale = kernel_.max_rate();
    t_ = hit ? t_ev : t_ + dt;
    ++steps_;
    // The step budget (limits.budget_factor times the estimate): a step that shrank without end
    // is a failure with its statistics, never a run that does not stop.
    if (static_cast<double>(steps_) > step_budget)
      throw SolverError("mpm", "step", 0, "STEP_BUDGET", t_,
                        fmt::format("{} steps (estimate {}, limits.budget_factor = {:g}); dt min {:.3g} s, last {:.3g} s",
                                    steps_, steps_est_, s_.limits.budget_factor, dt_min_, dt));
    dt_min_ = std::min(dt_min_, dt);
    dt_max_ = std::max(dt_max_, dt);
    if ((steps_ & 63) == 0) progress::report("mpm", t_, T_, steps_, dt);
    if (!std::isfinite(vmax_) || !std::isfinite(P_.sigma.back()) || !std::isfinite(P_.x.back()))
      throw SolverError("mpm", "step", 0, "NON_FINITE", t_, "a particle's velocity or stress is not finite");
    if (P_.x.front() < 0.0)
      throw SolverError("mpm", "step", 0, "PARTICLE_LEFT_ROD", t_, "a particle crossed the fixed end");
    if (fields_.active() && field_due_.due(t_)) snapshot(t_);
    return hit;
  }

  // At an event time: the gauges, the x-t row (once for the x-t times reached), the profiles.
  void on_event() {
    ++next_ev_;
    rec_.gauge(t_);
    while (next_xt_ < xts_.size() && xts_[next_xt_] <= t_ * (1.0 + 1e-12)) {
      if (next_xt_ + 1 == xts_.size() || xts_[next_xt_ + 1] > t_ * (1.0 + 1e-12)) rec_.xt(t_);
      ++next_xt_;
    }
    while (next_prof_ < prof_t_.size() && prof_t_[next_prof_] <= t_ * (1.0 + 1e-12)) {
      rec_.profile(prof_t_[next_prof_]);
      energy(prof_t_[next_prof_]);
      ++next_prof_;
    }
  }

  void snapshot(double ts) {
    const std::vector<double>& rate = kernel_.rates();
    for (std::size_t p = 0; p < P_.size(); ++p) {
      const double eps_dot = p < rate.size() ? rate[p] : 0.0;
      if constexpr (requires { law_.state; })
        fields_.set(p, P_.sigma[p], P_.v[p], P_.eps[p], law_.state[p], &law_.model, eps_dot);
      else
        fields_.set(p, P_.sigma[p], P_.v[p], P_.eps[p], State1D{}, nullptr, eps_dot);
    }
    fields_.emit(ts, P_.x);
  }

  void energy(double t) {
    EnergyRecord e;
    e.t = t;
    e.external_work = W_;
    double K = 0.0;
    for (std::size_t p = 0; p < P_.size(); ++p) K += 0.5 * P_.m[p] * P_.v[p] * P_.v[p];
    e.kinetic = K;
    e.stored = stored_();
    if constexpr (requires { law_.dissipated; }) {
      e.dissipated = law_.dissipated + law_.mix.dissipated;
      e.hypoelastic = law_.hypoelastic;
    }
    e.dissipated += kernel_.viscous_work();  // the artificial viscosity's share
    const double scale = std::max(std::abs(W_), 1e-300);
    e.balance_error = (W_ - e.kinetic - e.stored - e.dissipated - e.hypoelastic) / scale;
    rec_.energy_.push_back(e);
  }

  void write_stats(std::map<std::string, double>& st, double cpu) const {
    const double np = static_cast<double>(P_.size());
    st["steps"] = static_cast<double>(steps_);
    st["dt_s"] = dt_nominal_;
    st["dt_min_s"] = dt_min_;
    st["dt_max_s"] = dt_max_;
    st["dt_stable_s"] = dt_stable0_;
    st["particles"] = np;
    st["cells"] = s_.rod.cells;
    st["particle_updates"] = np * static_cast<double>(steps_);
    st["particle_updates_per_s"] = cpu > 0.0 ? np * static_cast<double>(steps_) / cpu : 0.0;
    // The updates the passes made (the particles at rest skipped, solver.mpm_skip_rest).
    st["particle_updates_active"] = kernel_.active_updates();
    st["grid_nodes"] = static_cast<double>(G_.size());
    st["end_position_m"] = kernel_.end_position();
    st["viscous_dissipated_J_per_m2"] = kernel_.viscous_work();
  }

  const Scene& s_;
  Particles& P_;
  mpm::Grid& G_;
  Law& law_;
  const std::function<double()>& stored_;
  const std::function<double()>& E_current_;
  mpm::Kernel<Shape> kernel_;
  StepRule rule_;
  const double T_;
  const std::vector<double> xts_;     // x-t times after 0 (core/sampling.hpp)
  const std::vector<double> events_;  // step targets: outputs and kinks of the history
  const double dt_stable0_, dt_user_, dt_nominal_;
  const long steps_est_;
  Recorder rec_;
  FieldSchedule field_due_;
  rod::FieldBuffers fields_;
  std::vector<double> prof_t_;
  double t_ = 0.0, vmax_ = 0.0, dt_min_ = 1e300, dt_max_ = 0.0, W_ = 0.0;
  long steps_ = 0;
  std::size_t next_xt_ = 0, next_prof_ = 0, next_ev_ = 0;
};

template <class Shape, class Law>
RodResult run(const Scene& s, Particles& P, mpm::Grid& G, Law& law, double E_stiff,
              const std::function<double()>& stored, const std::function<double()>& E_current,
              RodResult res, FieldSink* field_sink) {
  MpmRun<Shape, Law> r(s, P, G, law, E_stiff, stored, E_current, field_sink);
  return r.run(std::move(res));
}

template <class Shape>
RodResult dispatch_law(const Scene& s, Particles& P, mpm::Grid& G, RodResult res, FieldSink* fields) {
  const bool ref_vol = s.solver.mpm_strain == MpmStrain::reference;
  auto volume = [&P, ref_vol](std::size_t p) { return ref_vol ? P.V0[p] : P.V[p]; };
  if (s.physics.elastic()) {
    const double E = s.material.E_A;
    HookeLaw law{E, P.sigma};
    res.method += "/hooke";
    auto stored = [&] {
      double U = 0.0;
      for (std::size_t p = 0; p < P.size(); ++p) U += volume(p) * 0.5 * P.sigma[p] * P.sigma[p] / E;
      return U;
    };
    return run<Shape>(s, P, G, law, E, stored, [E] { return E; }, std::move(res), fields);
  }
  const Model1D model(s.material, s.physics);
  auto integ = make_point_integrator(s.solver.point_integrator, model, s.solver.point);
  res.method += "/" + std::string(integ->name());
  std::vector<State1D> state(P.size());
  std::vector<PointHint> hint(P.size());
  PointLaw law{model, state, hint, P, ref_vol, std::vector<double>(P.size(), 0.0),
               std::vector<double>(P.size(), 0.0)};
  law.E_max = std::max(s.material.E_A, model.modulus(state[0]));
  law.mix = {s.solver.mpm_cell_mix, static_cast<std::size_t>(s.rod.particles_per_cell)};
  law.rest_m_.assign(P.size(), 0.0);
  // Batched point integration for the SUNDIALS integrators (the others gain nothing from it).
  const auto& entry = point_integrator_entry(s.solver.point_integrator);
  law.batch = s.solver.point.batch && entry.traits.batchable;
  law.batch_blocks = PointLaw::batch_blocks_for(entry.id);
  // solver.threads: an integrator per further thread.
  law.lanes_.push_back({integ.get()});
  std::vector<std::unique_ptr<PointIntegrator>> more_integ;
  for (int l = 1; l < s.solver.threads; ++l) {
    more_integ.push_back(make_point_integrator(s.solver.point_integrator, model, s.solver.point));
    law.lanes_.push_back({more_integ.back().get()});
  }
  const std::size_t blocks = (P.size() + mpm::kBlock - 1) / mpm::kBlock;
  law.D_block.assign(blocks, 0.0);
  law.H_block.assign(blocks, 0.0);
  law.M_block.assign(blocks, 0.0);
  const std::size_t groups = (blocks + law.batch_blocks - 1) / law.batch_blocks;
  law.group_hint.assign(groups, PointHint{});
  // Batched: an integrator per group of blocks (the first is integ).
  if (law.batch)
    for (std::size_t g = 0; g < groups; ++g) {
      if (g > 0) more_integ.push_back(make_point_integrator(s.solver.point_integrator, model, s.solver.point));
      law.group_integ.push_back(g == 0 ? integ.get() : more_integ.back().get());
    }
  auto stored = [&] {
    double U = 0.0;
    for (std::size_t p = 0; p < P.size(); ++p) U += volume(p) * model.stored_energy(state[p]);
    return U;
  };
  // The stiffest modulus: E_A initially (and E_M if a material is stiffer in martensite).
  const double E_stiff = std::max(s.material.E_A, s.material.E_M);
  res = run<Shape>(s, P, G, law, E_stiff, stored, [&law] { return law.E_max; }, std::move(res), fields);
  PointStats ps = integ->stats();
  for (const auto& m : more_integ) ps += m->stats();
  if (law.mix.on()) res.stats["cell_mix_dissipated_J_per_m2"] = law.mix.dissipated;
  res.stats["point_calls"] = static_cast<double>(ps.calls);
  res.stats["point_elastic_skips"] = static_cast<double>(ps.elastic_skips);
  res.stats["point_steps"] = static_cast<double>(ps.steps);
  res.stats["point_rhs_evals"] = static_cast<double>(ps.rhs_evals);
  res.stats["point_jac_evals"] = static_cast<double>(ps.jac_evals);
  res.stats["point_nonlin_iters"] = static_cast<double>(ps.nonlin_iters);
  res.stats["point_lin_setups"] = static_cast<double>(ps.lin_setups);
  res.stats["point_error_test_fails"] = static_cast<double>(ps.error_test_fails);
  res.stats["point_conv_fails"] = static_cast<double>(ps.conv_fails);
  res.stats["point_not_converged"] = static_cast<double>(ps.not_converged);
  if (ps.continued > 0) res.stats["point_batch_continued"] = static_cast<double>(ps.continued);
  if (ps.not_converged > 0)
    res.notes.push_back("point integrator: " + std::to_string(ps.not_converged) +
                        " local iterations did not converge and were retried with sub-steps "
                        "(step halvings); every retry converged (a point that does not is a "
                        "solver failure)");
  return res;
}

// The MPM run with the shape functions Shape: particles, grid, then the constitutive law.
template <class Shape>
RodResult run_shaped(const Scene& s, FieldSink* fields) {
  const double L = s.rod.length, rho = s.rod.density, A = s.rod.area;
  const int cells = s.rod.cells, ppc = s.rod.particles_per_cell;
  const std::size_t n = static_cast<std::size_t>(cells) * static_cast<std::size_t>(ppc);
  const double dX = L / static_cast<double>(n);

  Particles P;
  P.X.resize(n);
  for (std::size_t p = 0; p < n; ++p) P.X[p] = (static_cast<double>(p) + 0.5) * dX;
  P.x = P.X;
  P.v.assign(n, 0.0);
  P.m.assign(n, rho * A * dX);
  P.V.assign(n, A * dX);
  P.V0 = P.V;
  P.l.assign(n, 0.5 * dX);
  P.sigma.assign(n, 0.0);
  P.eps.assign(n, 0.0);
  P.q.assign(n, 0.0);

  mpm::Grid G;
  G.h = L / cells;
  G.inv_h = 1.0 / G.h;
  G.resize(static_cast<std::size_t>(cells) + static_cast<std::size_t>(cells) / 8 + 8);

  RodResult res;
  res.solver = "mpm";
  res.method = name_of(s.solver.mpm_update) + "/" + name_of(s.solver.mpm_shape);
  // A velocity end moves the end nodes (kernel.hpp constrain_end): no traction mode to report.
  const std::string end = s.loading.kind == LoadKind::velocity
                              ? "velocity at the loaded end prescribed on the end node and beyond"
                              : "traction at the loaded end applied as '" + name_of(s.solver.mpm_traction) + "'" +
                                    (s.solver.mpm_traction == MpmTraction::layers
                                         ? " over " + std::to_string(s.solver.mpm_traction_layers) + " cell layers"
                                         : std::string());
  res.notes.push_back("mpm: " + end + "; strain measure '" + name_of(s.solver.mpm_strain) + "'");
  return dispatch_law<Shape>(s, P, G, std::move(res), fields);
}

// The MPM shape functions (shape.hpp): {id, name, run}.
constexpr MpmShapeEntry kShapes[] = {{MpmShape::linear, "linear", run_shaped<mpm::Linear>},
                                     {MpmShape::gimp, "gimp", run_shaped<mpm::Gimp>},
                                     {MpmShape::bspline2, "bspline2", run_shaped<mpm::BSpline2>}};

}  // namespace

std::span<const MpmShapeEntry> mpm_shapes() { return kShapes; }

RodResult run_mpm(const Scene& s, FieldSink* fields) {
  require_checked(s);
  return entry_of(mpm_shapes(), s.solver.mpm_shape).run(s, fields);
}

}  // namespace smawave
