#pragma once
// One rule for the times at which a rod solver samples its outputs at fixed times: the x-t
// snapshots (MPM, MOL, the reference), the gauges (MOL, the reference) and the full-field
// snapshots (FieldSchedule, MPM and MOL) are the multiples of an interval from t = 0 to the end
// time T:
//
//     uniform_times(dt, T) = { min(k dt, T) : k = 0, 1, ..., k dt <= T (1 + 1e-12) }
//
// so that a last multiple within round-off of T is T itself, and every time lies in [0, T].
// The intervals: x-t every output.xt_interval_ms (0: T / 300, xt_interval()); MOL gauges every
// min(x-t interval, T / 1000) (gauge_interval()).
//
// Not on this rule (docs/architecture.md says why): the MPM gauges, which sample at step ends
// (every step up to 20 000 rows, and at every output time); the gauge cross-correlation of the
// validation measures MPM's waves on those rows.
#include <algorithm>
#include <vector>

namespace smawave {

// dt > 0, T >= 0.
inline std::vector<double> uniform_times(double dt, double T) {
  std::vector<double> v;
  for (long k = 0;; ++k) {
    const double t = static_cast<double>(k) * dt;
    if (t > T * (1.0 + 1e-12)) break;
    v.push_back(std::min(t, T));
  }
  return v;
}

// output.xt_interval (s): the x-t snapshot interval; 0 (automatic) is T / 300.
inline double xt_interval(double interval, double T) { return interval > 0.0 ? interval : T / 300.0; }

// The gauge interval of a solver that samples its gauges at fixed times (MOL, the reference).
inline double gauge_interval(double xt_dt, double T) { return std::min(xt_dt, T / 1000.0); }

}  // namespace smawave
