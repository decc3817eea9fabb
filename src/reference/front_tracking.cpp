// Front tracking for the rod on a polygon sigma(eps): see front_tracking.hpp.
#include "smawave/reference/front_tracking.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <queue>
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
  }

  TrackingResult run();

 private:
  // Alive fronts form a doubly linked list in spatial order (ids into r_.fronts); the state
  // right of a front is its front.right, the state left of the first one is left_state_.
  // Fronts never change once born, so the meeting time of two neighbours is fixed while both
  // live and stay neighbours: events sit in a min-heap and are checked when popped.
  enum class Ev { collision, wall, loaded_end };
  struct Event {
    double t;
    Ev kind;
    int a, b;  // collision: a left of b; wall / loaded_end: a
    unsigned ga = 0, gb = 0;  // generations of the slots a, b when scheduled
    bool operator>(const Event& o) const { return t > o.t; }
  };
  static constexpr int none = -1;
  const TrackedFront& F(int id) const { return r_.fronts[static_cast<std::size_t>(id)]; }
  bool alive(int id) const { return !std::isfinite(F(id).t1); }
  State state_left_of(int id) const { return prev_[id] == none ? left_state_ : F(prev_[id]).front.right; }
  State right_state() const { return tail_ == none ? left_state_ : F(tail_).front.right; }
  Side bc() const { return p_.traction ? Side::traction(bc_) : Side::velocity(bc_); }

  void schedule_pair(int a, int b, double t);
  void schedule_ends(double t);
  // Replace the alive fronts first..last (inclusive; none for an empty range inserted after
  // `after`) by the solution's fronts born at (t, x).
  void splice(int first, int last, int after, const RiemannSolution& sol, double t, double x,
              Origin origin);
  // The wave each new front belongs to (see splice).
  std::vector<int> wave_identities(const std::vector<Front>& fr, const std::vector<int>& removed, Origin origin,
                                   double t, double x);
  // Inserts the new fronts after `left`; returns the last one inserted (or `left`).
  int insert_fronts(const std::vector<Front>& fr, const std::vector<int>& wave, const RiemannSolution& sol,
                    int left, double t, double x);
  int new_wave(const std::vector<Front>& fr, std::size_t a, std::size_t b, Origin o, double t,
               double x);
  void check(const Front& f, double t, double x);
  void snapshot(double t);

  const Curve& c_;
  const TrackingProblem& p_;
  const RiemannSolver& solve_;
  TrackingResult r_;
  std::vector<int> prev_, next_;
  std::vector<unsigned> gen_;  // slot generation (slots are reused when no history is kept)
  std::vector<int> free_;      // dead slots to reuse
  int head_ = none, tail_ = none;
  std::size_t alive_count_ = 0;
  State left_state_;
  std::priority_queue<Event, std::vector<Event>, std::greater<Event>> queue_;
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
  double sw = 0.0, ss = 0.0;
  for (std::size_t k = a; k < b; ++k) {
    const double ds = std::abs(c_.sigma_at(fr[k].right.eps) - c_.sigma_at(fr[k].left.eps));
    sw += ds * std::abs(fr[k].speed);
    ss += ds;
  }
  w.speed_mean = ss > 0.0 ? sw / ss : 0.5 * (w.speed_leading + w.speed_trailing);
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

void Tracker::schedule_pair(int a, int b, double t) {
  if (a == none || b == none) return;
  const double s0 = F(a).front.speed, s1 = F(b).front.speed;
  if (s0 - s1 <= 1e-12 * (std::abs(s0) + std::abs(s1))) return;
  const double dt = std::max((F(b).x(t) - F(a).x(t)) / (s0 - s1), 0.0);
  queue_.push({t + dt, Ev::collision, a, b, gen_[a], gen_[b]});
}

void Tracker::schedule_ends(double t) {
  if (head_ != none && F(head_).front.speed < 0.0)
    queue_.push({t + std::max(F(head_).x(t) / -F(head_).front.speed, 0.0), Ev::wall, head_, none,
                 gen_[head_], 0});
  if (tail_ != none && F(tail_).front.speed > 0.0)
    queue_.push({t + std::max((p_.length - F(tail_).x(t)) / F(tail_).front.speed, 0.0),
                 Ev::loaded_end, tail_, none, gen_[tail_], 0});
}

// Wave identity of the new fronts: a wave crossing waves of the other family keeps its
// identity; in an overtaking, an outgoing group continues the incoming wave of the same kind
// (the overtaking one first), else a new wave is born.
std::vector<int> Tracker::wave_identities(const std::vector<Front>& fr, const std::vector<int>& removed,
                                          Origin origin, double t, double x) {
  std::vector<int> wave(fr.size(), -1);
  const auto groups = group_fronts(fr);
  for (int fam : {-1, +1}) {
    std::vector<int> incoming;  // waves of this family among the removed fronts, spatial order
    for (int id : removed)
      if (F(id).front.family == fam) incoming.push_back(F(id).wave);
    if (fam < 0) std::reverse(incoming.begin(), incoming.end());  // behind (overtaking) first
    const bool single = !incoming.empty() &&
        std::all_of(incoming.begin(), incoming.end(), [&](int w) { return w == incoming[0]; });
    for (std::size_t a = 0; a < fr.size();) {
      std::size_t b = a + 1;
      while (b < fr.size() && groups[b] == groups[a]) ++b;
      if (fr[a].family == fam) {
        int w = single ? incoming[0] : -1;
        for (std::size_t k = 0; w < 0 && k < incoming.size(); ++k) {
          const auto& wi = r_.waves[static_cast<std::size_t>(incoming[k])];
          if (wi.stage == fr[a].stage && wi.follows_curve == fr[a].follows_curve) w = incoming[k];
        }
        if (w < 0) w = new_wave(fr, a, b, origin, t, x);
        for (std::size_t k = a; k < b; ++k) wave[k] = w;
      }
      a = b;
    }
  }
  return wave;
}

int Tracker::insert_fronts(const std::vector<Front>& fr, const std::vector<int>& wave, const RiemannSolution& sol,
                           int left, double t, double x) {
  for (std::size_t k = 0; k < fr.size(); ++k) {
    TrackedFront tf;
    tf.front = fr[k];
    tf.wave = wave[k];
    tf.x0 = x;
    tf.t0 = t;
    if (k + 1 == fr.size()) tf.front.right = sol.right;
    r_.waves[static_cast<std::size_t>(wave[k])].alive += 1;
    int id;
    if (!free_.empty()) {
      id = free_.back();
      free_.pop_back();
      r_.fronts[static_cast<std::size_t>(id)] = tf;
      prev_[id] = left;
      next_[id] = none;
      ++gen_[id];
    } else {
      r_.fronts.push_back(tf);
      id = static_cast<int>(r_.fronts.size()) - 1;
      prev_.push_back(left);
      next_.push_back(none);
      gen_.push_back(0);
    }
    ++r_.fronts_born;
    if (left == none) head_ = id; else next_[left] = id;
    left = id;
    ++alive_count_;
    check(fr[k], t, x);
  }
  return left;
}

void Tracker::splice(int first, int last, int after, const RiemannSolution& sol, double t,
                     double x, Origin origin) {
  // Drop fronts of vanishing strength (rounding of the middle state).
  const double tiny = 1e-13 * std::max(c_.eps.back(), 1e-12);
  std::vector<Front> fr;
  for (const auto& f : sol.fronts)
    if (std::abs(f.right.eps - f.left.eps) > tiny) fr.push_back(f);
  std::vector<int> removed;
  if (first != none)
    for (int id = first;; id = next_[id]) {
      removed.push_back(id);
      if (id == last) break;
    }
  const int before = first != none ? prev_[first] : after;
  const int beyond = last != none ? next_[last] : (after == none ? head_ : next_[after]);
  const std::vector<int> wave = wave_identities(fr, removed, origin, t, x);
  // Kill the old fronts.
  for (int id : removed) {
    auto& tf = r_.fronts[static_cast<std::size_t>(id)];
    tf.x1 = x;
    tf.t1 = t;
    r_.waves[static_cast<std::size_t>(tf.wave)].alive -= 1;
    --alive_count_;
  }
  // Insert the new ones between `before` and `beyond`.
  const int left = insert_fronts(fr, wave, sol, before, t, x);
  if (left == none) head_ = beyond; else next_[left] = beyond;
  if (beyond == none) tail_ = left; else prev_[beyond] = left;
  // The states outside the range become the solution's outer states (boundary states).
  if (before == none) left_state_ = sol.left;
  else r_.fronts[static_cast<std::size_t>(before)].front.right = sol.left;
  if (fr.empty()) {
    if (before == none) left_state_ = sol.right;
    else r_.fronts[static_cast<std::size_t>(before)].front.right = sol.right;
  }
  for (int id : removed) {
    auto& wr = r_.waves[static_cast<std::size_t>(F(id).wave)];
    if (wr.alive == 0 && !wr.died_t) {
      wr.died_t = t;
      wr.died_x = x;
    }
  }
  if (!p_.keep_history) free_.insert(free_.end(), removed.begin(), removed.end());
  // New neighbour pairs and end events.
  const int first_new = before == none ? head_ : next_[before];
  for (int id = before == none ? first_new : before; id != none && id != beyond; id = next_[id])
    schedule_pair(id, next_[id], t);
  schedule_ends(t);
  r_.max_alive = std::max(r_.max_alive, alive_count_);
  if (alive_count_ > p_.max_fronts)
    throw SolverError("reference", "track_fronts", static_cast<int>(alive_count_),
                      "TOO_MANY_FRONTS", t,
                      "more than " + std::to_string(p_.max_fronts) + " fronts alive");
}

void Tracker::snapshot(double t) {
  Snapshot s;
  s.t = t;
  s.x.reserve(alive_count_);
  s.states.reserve(alive_count_ + 1);
  s.states.push_back(left_state_);
  for (int id = head_; id != none; id = next_[id]) {
    s.x.push_back(std::clamp(F(id).x(t), 0.0, p_.length));
    s.states.push_back(F(id).front.right);
  }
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
  for (;;) {
    // Discard events that no longer hold.
    while (!queue_.empty()) {
      const Event& e = queue_.top();
      bool valid = gen_[e.a] == e.ga && alive(e.a);
      if (valid && e.kind == Ev::collision)
        valid = gen_[e.b] == e.gb && alive(e.b) && next_[e.a] == e.b;
      if (valid && e.kind == Ev::wall) valid = prev_[e.a] == none;
      if (valid && e.kind == Ev::loaded_end) valid = next_[e.a] == none;
      if (valid) break;
      queue_.pop();
    }
    const double t_sample = next_sample < samples.size() ? samples[next_sample] : HUGE_VAL;
    const double t_step = next_step < p_.step_times.size() ? p_.step_times[next_step] : HUGE_VAL;
    const double t_event = queue_.empty() ? HUGE_VAL : queue_.top().t;
    const double tn = std::min({t_sample, t_step, t_event});
    if (tn > p_.end_time) {
      while (next_sample < samples.size()) snapshot(samples[next_sample++]);
      break;
    }
    if (t_sample == tn) {  // samples first at equal times
      snapshot(tn);
      ++next_sample;
      continue;
    }
    const double t = tn;
    if (++r_.events > p_.max_events)
      throw SolverError("reference", "track_fronts", static_cast<int>(r_.events), "TOO_MANY_EVENTS",
                        t, "more than " + std::to_string(p_.max_events) + " interactions");
    if (t_step == tn) {
      bc_ = p_.step_values[next_step++];
      const auto sol = solve_(c_, rho, Side::of(right_state()), bc());
      splice(none, none, tail_, sol, t, L, Origin::loaded_end);
      continue;
    }
    const Event e = queue_.top();
    queue_.pop();
    if (e.kind == Ev::wall) {
      ++r_.boundary_hits;
      const State incident = F(e.a).front.right;
      const auto sol = solve_(c_, rho, Side::velocity(0.0), Side::of(incident));
      const std::size_t before = r_.waves.size();
      splice(e.a, e.a, none, sol, t, 0.0, Origin::fixed_end);
      if (!r_.first_reflection.present) {
        r_.first_reflection.present = true;
        r_.first_reflection.t = t;
        r_.first_reflection.incident = incident;
        r_.first_reflection.wall = sol.middle;
        for (std::size_t w = before; w < r_.waves.size(); ++w)
          r_.first_reflection.waves.push_back(static_cast<int>(w));
      }
    } else if (e.kind == Ev::loaded_end) {
      ++r_.boundary_hits;
      const auto sol = solve_(c_, rho, Side::of(state_left_of(e.a)), bc());
      splice(e.a, e.a, none, sol, t, L, Origin::loaded_end);
    } else {
      ++r_.collisions;
      const double xc = std::clamp(F(e.a).x(t), 0.0, L);
      int k0 = e.a, k1 = e.b;
      while (prev_[k0] != none && std::abs(F(prev_[k0]).x(t) - xc) <= tolx) k0 = prev_[k0];
      while (next_[k1] != none && std::abs(F(next_[k1]).x(t) - xc) <= tolx) k1 = next_[k1];
      const auto sol = solve_(c_, rho, Side::of(state_left_of(k0)), Side::of(F(k1).front.right));
      splice(k0, k1, none, sol, t, xc, Origin::interaction);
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
