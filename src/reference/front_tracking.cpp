// Front tracking for the rod on a polygon sigma(eps): see front_tracking.hpp.
#include "smawave/reference/front_tracking.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "smawave/core/error.hpp"

namespace smawave::reference {

State Snapshot::at(double xq) const {
  const auto it = std::upper_bound(x.begin(), x.end(), xq);
  return states[static_cast<std::size_t>(it - x.begin())];
}

namespace {

using Origin = WaveRecord::Origin;

bool same_kind(const Front& a, const Front& b) {
  return a.follows_curve && b.follows_curve && a.stage == b.stage;
}

// Groups of consecutive fronts of one family that form one wave (a fan of same-stage fronts that
// follow the curve, or one bridging shock). Returns group index per front.
std::vector<int> group_fronts(const std::vector<Front>& fr) {
  std::vector<int> g(fr.size(), 0);
  for (std::size_t k = 1; k < fr.size(); ++k)
    g[k] = g[k - 1] + ((fr[k].family == fr[k - 1].family && same_kind(fr[k], fr[k - 1])) ? 0 : 1);
  return g;
}

class Tracker {
 public:
  Tracker(const Curve& c, const TrackingProblem& p, const RiemannSolver& s)
      : c_(c), p_(p), solve_(s) {
    for (double v : p.step_values) load_scale_ = std::max(load_scale_, std::abs(v));
    if (p.traction) sigma_scale_ = load_scale_;
    else sigma_scale_ = c.sigma.back();
    states_.push_back(State{});
  }

  TrackingResult run();

 private:
  enum class Ev { end, sample, step, collision, wall, loaded_end };
  double pos(std::size_t k, double t) const { return r_.fronts[alive_[k]].x(t); }
  double speed(std::size_t k) const { return r_.fronts[alive_[k]].front.speed; }
  Side bc() const { return p_.traction ? Side::traction(bc_) : Side::velocity(bc_); }

  // Replace alive fronts [i0, i1) by the solution's fronts born at (t, x); the states outside
  // become sol.left / sol.right (boundary states included).
  void splice(std::size_t i0, std::size_t i1, const RiemannSolution& sol, double t, double x,
              Origin origin);
  int new_wave(const std::vector<Front>& fr, std::size_t a, std::size_t b, Origin o, double t,
               double x);
  void check(const Front& f, double t, double x);
  void snapshot(double t);

  const Curve& c_;
  const TrackingProblem& p_;
  const RiemannSolver& solve_;
  TrackingResult r_;
  std::vector<std::size_t> alive_;  // indices into r_.fronts, in spatial order
  std::vector<State> states_;       // alive_.size() + 1
  double bc_ = 0.0;
  double load_scale_ = 0.0, sigma_scale_ = 1.0;
};

int Tracker::new_wave(const std::vector<Front>& fr, std::size_t a, std::size_t b, Origin o,
                      double t, double x) {
  WaveRecord w;
  w.family = fr[a].family;
  w.stage = fr[a].stage;
  w.follows_curve = fr[a].follows_curve;
  w.origin = o;
  w.born_t = t;
  w.born_x = x;
  // Leading front: the first in the direction of motion.
  const Front& lead = w.family < 0 ? fr[a] : fr[b - 1];
  const Front& trail = w.family < 0 ? fr[b - 1] : fr[a];
  w.speed_leading = std::abs(lead.speed);
  w.speed_trailing = std::abs(trail.speed);
  w.ahead = lead.ahead();
  w.behind = trail.behind();
  w.fronts = static_cast<int>(b - a);
  r_.waves.push_back(w);
  return static_cast<int>(r_.waves.size()) - 1;
}

void Tracker::check(const Front& f, double t, double x) {
  const double ea = f.ahead().eps, eb = f.behind().eps;
  if (!r_.out_of_range && (eb > c_.eps.back() || eb < -c_.eps[1]))
    r_.out_of_range = Violation{t, x, 0.0, eb};
  if (eb >= ea) return;
  if (f.stage == Stage::austenite_elastic || f.stage == Stage::martensite_elastic) return;
  const double ds = c_.sigma_at(ea) - c_.sigma_at(eb);
  if (ds <= p_.violation_tolerance * sigma_scale_) return;
  r_.violations.push_back(Violation{t, x, ds, ea});
  if (p_.stop_on_violation)
    throw InputError("", "reference", "t = " + std::to_string(t * 1e3) + " ms, x = " +
                                          std::to_string(x) + " m",
                     "the solution unloads by " + std::to_string(ds * 1e-6) +
                         " MPa outside an elastic stage: the backbone reference is not valid "
                         "there (hypoelastic model without reverse transformation)");
}

void Tracker::splice(std::size_t i0, std::size_t i1, const RiemannSolution& sol, double t,
                     double x, Origin origin) {
  // Drop fronts of vanishing strength (rounding of the middle state).
  const double tiny = 1e-13 * std::max(c_.eps.back(), 1e-12);
  std::vector<Front> fr;
  for (const auto& f : sol.fronts)
    if (std::abs(f.right.eps - f.left.eps) > tiny) fr.push_back(f);
  // Wave identity of the new fronts.
  std::vector<int> wave(fr.size(), -1);
  const auto groups = group_fronts(fr);
  for (int fam : {-1, +1}) {
    std::vector<int> incoming;  // waves of this family among the removed fronts, spatial order
    for (std::size_t k = i0; k < i1; ++k)
      if (r_.fronts[alive_[k]].front.family == fam) incoming.push_back(r_.fronts[alive_[k]].wave);
    bool single = !incoming.empty() &&
                  std::all_of(incoming.begin(), incoming.end(), [&](int w) { return w == incoming[0]; });
    // The overtaking wave is the one behind: rightmost for family -1, leftmost for +1.
    const int behind = incoming.empty() ? -1 : (fam < 0 ? incoming.back() : incoming.front());
    for (std::size_t a = 0; a < fr.size();) {
      std::size_t b = a + 1;
      while (b < fr.size() && groups[b] == groups[a]) ++b;
      if (fr[a].family == fam) {
        int w = -1;
        if (single) {
          w = incoming[0];
        } else if (behind >= 0) {
          const auto& wb = r_.waves[static_cast<std::size_t>(behind)];
          if (wb.stage == fr[a].stage && wb.follows_curve == fr[a].follows_curve) w = behind;
        }
        if (w < 0) w = new_wave(fr, a, b, origin, t, x);
        for (std::size_t k = a; k < b; ++k) wave[k] = w;
      }
      a = b;
    }
  }
  // Kill the old fronts.
  std::vector<int> touched;
  for (std::size_t k = i0; k < i1; ++k) {
    auto& tf = r_.fronts[alive_[k]];
    tf.x1 = x;
    tf.t1 = t;
    r_.waves[static_cast<std::size_t>(tf.wave)].alive -= 1;
    touched.push_back(tf.wave);
  }
  // Insert the new ones.
  std::vector<std::size_t> ids;
  std::vector<State> st;
  st.push_back(sol.left);
  for (std::size_t k = 0; k < fr.size(); ++k) {
    TrackedFront tf;
    tf.front = fr[k];
    tf.wave = wave[k];
    tf.x0 = x;
    tf.t0 = t;
    r_.waves[static_cast<std::size_t>(wave[k])].alive += 1;
    r_.fronts.push_back(tf);
    ids.push_back(r_.fronts.size() - 1);
    if (k + 1 < fr.size()) st.push_back(fr[k].right);
    check(fr[k], t, x);
  }
  st.push_back(sol.right);
  for (int w : touched) {
    auto& wr = r_.waves[static_cast<std::size_t>(w)];
    if (wr.alive == 0 && !wr.died_t) {
      wr.died_t = t;
      wr.died_x = x;
    }
  }
  alive_.erase(alive_.begin() + static_cast<std::ptrdiff_t>(i0),
               alive_.begin() + static_cast<std::ptrdiff_t>(i1));
  alive_.insert(alive_.begin() + static_cast<std::ptrdiff_t>(i0), ids.begin(), ids.end());
  // states_[i0] .. states_[i1] are replaced by st.
  states_.erase(states_.begin() + static_cast<std::ptrdiff_t>(i0),
                states_.begin() + static_cast<std::ptrdiff_t>(i1) + 1);
  states_.insert(states_.begin() + static_cast<std::ptrdiff_t>(i0), st.begin(), st.end());
  r_.max_alive = std::max(r_.max_alive, alive_.size());
  if (alive_.size() > p_.max_fronts)
    throw SolverError("reference", "track_fronts", static_cast<int>(alive_.size()),
                      "TOO_MANY_FRONTS", t,
                      "more than " + std::to_string(p_.max_fronts) + " fronts alive");
}

void Tracker::snapshot(double t) {
  Snapshot s;
  s.t = t;
  s.x.reserve(alive_.size());
  for (std::size_t k = 0; k < alive_.size(); ++k) s.x.push_back(std::clamp(pos(k, t), 0.0, p_.length));
  s.states = states_;
  r_.snapshots.push_back(std::move(s));
}

TrackingResult Tracker::run() {
  std::vector<double> samples;
  for (double ts : p_.sample_times)
    if (ts >= 0.0 && ts <= p_.end_time) samples.push_back(ts);
  std::sort(samples.begin(), samples.end());
  std::size_t next_sample = 0, next_step = 0;
  const double L = p_.length, rho = p_.density;
  const double tolx = 1e-12 * L;
  double t = 0.0;
  for (;;) {
    double tn = p_.end_time;
    Ev ev = Ev::end;
    std::size_t idx = 0;
    auto consider = [&](double tc, Ev e, std::size_t i) {
      if (tc < tn) {  // ties: the first considered (samples before events)
        tn = tc; ev = e; idx = i;
      }
    };
    if (next_sample < samples.size()) consider(samples[next_sample], Ev::sample, 0);
    if (next_step < p_.step_times.size() && p_.step_times[next_step] <= p_.end_time)
      consider(std::max(p_.step_times[next_step], t), Ev::step, 0);
    const std::size_t n = alive_.size();
    for (std::size_t k = 0; k + 1 < n; ++k) {
      const double s0 = speed(k), s1 = speed(k + 1);
      if (s0 - s1 <= 1e-12 * (std::abs(s0) + std::abs(s1))) continue;
      const double dt = std::max((pos(k + 1, t) - pos(k, t)) / (s0 - s1), 0.0);
      consider(t + dt, Ev::collision, k);
    }
    if (n > 0 && speed(0) < 0.0) consider(t + std::max(pos(0, t) / -speed(0), 0.0), Ev::wall, 0);
    if (n > 0 && speed(n - 1) > 0.0)
      consider(t + std::max((L - pos(n - 1, t)) / speed(n - 1), 0.0), Ev::loaded_end, n - 1);
    t = tn;
    if (ev == Ev::end) {
      while (next_sample < samples.size()) snapshot(samples[next_sample++]);
      break;
    }
    if (ev == Ev::sample) {
      snapshot(t);
      ++next_sample;
      continue;
    }
    if (++r_.events > p_.max_events)
      throw SolverError("reference", "track_fronts", static_cast<int>(r_.events), "TOO_MANY_EVENTS",
                        t, "more than " + std::to_string(p_.max_events) + " interactions");
    if (ev == Ev::step) {
      bc_ = p_.step_values[next_step++];
      const auto sol = solve_(c_, rho, Side::of(states_.back()), bc());
      splice(n, n, sol, t, L, Origin::loaded_end);
    } else if (ev == Ev::wall) {
      ++r_.boundary_hits;
      const State incident = states_[1];
      const auto sol = solve_(c_, rho, Side::velocity(0.0), Side::of(states_[1]));
      const std::size_t before = r_.waves.size();
      splice(0, 1, sol, t, 0.0, Origin::fixed_end);
      if (!r_.first_reflection.present) {
        r_.first_reflection.present = true;
        r_.first_reflection.t = t;
        r_.first_reflection.incident = incident;
        r_.first_reflection.wall = sol.middle;
        for (std::size_t w = before; w < r_.waves.size(); ++w)
          r_.first_reflection.waves.push_back(static_cast<int>(w));
      }
    } else if (ev == Ev::loaded_end) {
      ++r_.boundary_hits;
      const auto sol = solve_(c_, rho, Side::of(states_[n - 1]), bc());
      splice(n - 1, n, sol, t, L, Origin::loaded_end);
    } else {  // collision
      ++r_.collisions;
      const double xc = std::clamp(pos(idx, t), 0.0, L);
      std::size_t k0 = idx, k1 = idx + 1;
      while (k0 > 0 && std::abs(pos(k0 - 1, t) - xc) <= tolx) --k0;
      while (k1 + 1 < n && std::abs(pos(k1 + 1, t) - xc) <= tolx) ++k1;
      const auto sol = solve_(c_, rho, Side::of(states_[k0]), Side::of(states_[k1 + 1]));
      splice(k0, k1 + 1, sol, t, xc, Origin::interaction);
    }
  }
  return std::move(r_);
}

}  // namespace

double arrival_time(const TrackingResult& r, const Curve& c, double x, double level) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& tf : r.fronts) {
    const Front& f = tf.front;
    if (!(c.sigma_at(f.behind().eps) >= level && c.sigma_at(f.ahead().eps) < level)) continue;
    if (f.speed == 0.0) continue;
    const double t = tf.t0 + (x - tf.x0) / f.speed;
    if (t >= tf.t0 && t <= tf.t1 && t < best) best = t;
  }
  return best;
}

TrackingResult track_fronts(const Curve& polygon, const TrackingProblem& problem,
                            const RiemannSolver& solver) {
  if (problem.step_times.size() != problem.step_values.size())
    throw InternalError("track_fronts: step_times and step_values differ in size");
  Tracker tr(polygon, problem, solver);
  return tr.run();
}

}  // namespace smawave::reference
