#pragma once
// A loading history: piecewise-constant (default) or piecewise-linear (ramp) in time.
// Times in s, values in SI (Pa for traction, m/s for velocity).
// Piecewise-constant: value(t) = values[i] for times[i] <= t < times[i+1]; before times[0], 0;
// after the last time, the last value.
// Piecewise-linear: linear interpolation between (times[i], values[i]); before times[0] the
// value is 0 ramping linearly from t = 0 if times[0] > 0, else values[0]; after the last, held.
#include <vector>

namespace smawave {

class History {
 public:
  History() = default;
  History(std::vector<double> times_s, std::vector<double> values, bool ramp);
  double value(double t) const;
  // Times at which value(t) has a kink or jump (for integrator restarts).
  const std::vector<double>& breakpoints() const noexcept { return times_; }
  const std::vector<double>& values() const noexcept { return values_; }
  bool ramp() const noexcept { return ramp_; }
  bool empty() const noexcept { return times_.empty(); }
  // Largest |value| over the history.
  double max_abs() const;

 private:
  std::vector<double> times_, values_;
  bool ramp_ = false;
};

}  // namespace smawave
