#pragma once
// Shared by the MPM and MOL Fig. 10 tests: the least-squares line x(t) = x0 - speed t through
// the front positions each test finds its own way, so that the two rods are measured alike.
#include <cstddef>
#include <vector>

namespace smawave::test {

struct Line {
  double speed = 0.0;  // m/s, towards the fixed end (positive)
  double x0 = 0.0;     // m, position at t = 0 (extrapolated)
  int n = 0;           // samples fitted
};

inline Line fit_front_line(const std::vector<double>& t, const std::vector<double>& x) {
  double St = 0, Sx = 0, Stt = 0, Stx = 0;
  const int n = static_cast<int>(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) {
    St += t[i];
    Sx += x[i];
    Stt += t[i] * t[i];
    Stx += t[i] * x[i];
  }
  Line l;
  l.n = n;
  if (n < 2) return l;
  const double slope = (n * Stx - St * Sx) / (n * Stt - St * St);
  l.speed = -slope;
  l.x0 = (Sx - slope * St) / n;
  return l;
}

}  // namespace smawave::test
