#include "smawave/core/history.hpp"

#include <algorithm>
#include <cmath>

#include "smawave/core/error.hpp"

namespace smawave {

History::History(std::vector<double> times_s, std::vector<double> values, bool ramp)
    : times_(std::move(times_s)), values_(std::move(values)), ramp_(ramp) {
  if (times_.size() != values_.size())
    throw InternalError("History: times and values differ in length");
}

double History::value(double t) const {
  if (times_.empty()) return 0.0;
  if (!ramp_) {
    if (t < times_.front()) return 0.0;
    auto it = std::upper_bound(times_.begin(), times_.end(), t);
    return values_[static_cast<std::size_t>(it - times_.begin()) - 1];
  }
  if (t <= times_.front()) {
    if (times_.front() <= 0.0) return values_.front();
    return values_.front() * std::max(t, 0.0) / times_.front();
  }
  if (t >= times_.back()) return values_.back();
  auto it = std::upper_bound(times_.begin(), times_.end(), t);
  const std::size_t i = static_cast<std::size_t>(it - times_.begin());
  const double w = (t - times_[i - 1]) / (times_[i] - times_[i - 1]);
  return (1.0 - w) * values_[i - 1] + w * values_[i];
}

double History::max_abs() const {
  double m = 0.0;
  for (double v : values_) m = std::max(m, std::abs(v));
  return m;
}

}  // namespace smawave
