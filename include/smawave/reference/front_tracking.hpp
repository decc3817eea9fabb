#pragma once
// Front tracking (Dafermos; Holden and Risebro) for the rod on a polygon sigma(eps).
//
// On a piecewise-linear sigma every wave is a discontinuity moving at constant speed, so the
// solution is exact for the polygon: fronts run straight until two of them meet, a front hits
// an end of the rod, or the load changes; each such event is a Riemann problem (riemann.hpp)
// whose fronts replace the old ones. x = 0 is the fixed end (v = 0, the reflection), x = L the
// loaded end (traction or velocity, piecewise constant in time). The rod starts at rest,
// unstrained. As the polygon is refined the solution converges to the entropy solution of
// the p-system with the true backbone.
//
// Validity: sigma(eps) is the backbone of monotone loading. A front that unloads a point
// (eps decreases) is consistent with the model only inside one elastic stage (austenite or
// martensite), where loading and unloading follow the same line; elsewhere the model would
// unload elastically from a history-dependent state (no reverse transformation), which this
// reference cannot represent. Such fronts are recorded in `violations` (time, place, size); the
// tracking continues on the backbone (a nonlinear-elastic continuation) unless the caller
// asked to stop.
#include <limits>
#include <optional>
#include <vector>

#include "smawave/reference/riemann.hpp"

namespace smawave::reference {

struct TrackingProblem {
  double length = 1.0;     // m
  double density = 6450;   // kg/m^3
  bool traction = true;    // loaded end: traction (Pa) or velocity (m/s)
  std::vector<double> step_times;   // s, increasing; value step_values[k] holds from step_times[k]
  std::vector<double> step_values;  // Pa or m/s (before step_times[0]: 0)
  double end_time = 0.3e-3;         // s
  std::vector<double> sample_times; // s, snapshots wanted (sorted inside)
  long max_events = 3'000'000;
  std::size_t max_fronts = 20000;
  bool stop_on_violation = false;   // true: throw InputError at the first violation
  double violation_tolerance = 1e-6;  // Pa relative to the largest load: smaller ones ignored
  // true: TrackingResult::fronts keeps every front ever born (arrival_time needs it); false:
  // the slots of dead fronts are reused (memory bounded by the fronts alive at once).
  bool keep_history = true;
};

struct TrackedFront {
  Front front;
  int wave = -1;  // index into TrackingResult::waves
  double x0 = 0.0, t0 = 0.0;  // birth
  double x1 = 0.0, t1 = std::numeric_limits<double>::infinity();  // death
  double x(double t) const noexcept { return x0 + front.speed * (t - t0); }
};

// A wave = the fronts of one family born together in one event that form one fan (fronts that
// follow the curve, same stage) or one shock; it keeps its identity when it crosses waves of
// the other family; in an overtaking the overtaking wave continues if its kind is unchanged,
// else a new wave is born there. It dies when its last front is gone.
struct WaveRecord {
  int family = -1;
  Stage stage = Stage::mixed;   // mixed: composite (bridges stages)
  bool follows_curve = true;    // fan (or a contact on a linear stage) vs bridging shock
  enum class Origin { loaded_end, fixed_end, interaction } origin = Origin::loaded_end;
  double born_t = 0.0, born_x = 0.0;
  double speed_leading = 0.0, speed_trailing = 0.0;  // |speed| of first/last front at birth
  // |speed| averaged over the fronts weighted by their stress jumps: the speed at which the
  // bulk of the wave's stress travels (a fan's edges can be far apart when the curve bends
  // sharply, e.g. the overstress knee of the driven backbone).
  double speed_mean = 0.0;
  State ahead, behind;          // at birth
  std::optional<double> died_t, died_x;
  int fronts = 0;               // fronts at birth
  int alive = 0;                // fronts alive now (internal bookkeeping)
};

struct Snapshot {
  double t = 0.0;
  std::vector<double> x;       // front positions, increasing
  std::vector<State> states;   // x.size() + 1 states between them
  State at(double x) const;
};

struct Violation {
  double t = 0.0, x = 0.0;
  double dsigma = 0.0;   // Pa, stress drop across the unloading front
  double eps = 0.0;      // strain ahead
};

struct WallReflection {
  bool present = false;
  double t = 0.0;
  State incident, wall;  // state arriving at x = 0, and the wall state after the reflection
  std::vector<int> waves;  // the waves born at the wall
};

struct TrackingResult {
  std::vector<Snapshot> snapshots;    // at the sorted sample times
  std::vector<TrackedFront> fronts;   // every front ever born (keep_history), else the slots
  long fronts_born = 0;
  std::vector<WaveRecord> waves;
  WallReflection first_reflection;
  std::vector<Violation> violations;  // unloading outside an elastic stage
  std::optional<Violation> out_of_range;  // first state beyond the polygon's strain range
  long events = 0, collisions = 0, boundary_hits = 0;
  std::size_t max_alive = 0;
};

// First time at which the stress at x reaches `level` (in the loading direction), from the
// exact front history (not from the sampled snapshots); +infinity if it never does.
double arrival_time(const TrackingResult& result, const Curve& polygon, double x, double level);

TrackingResult track_fronts(const Curve& polygon, const TrackingProblem& problem,
                            const RiemannSolver& solver = riemann_exact);

}  // namespace smawave::reference
