#pragma once
// The median the analysis layer uses everywhere: the element of rank size/2 (the upper median of
// an even count), found with nth_element on a copy. v must not be empty.
#include <algorithm>
#include <cstddef>
#include <vector>

namespace smawave::detail {

inline double median(std::vector<double> v) {
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

}  // namespace smawave::detail
