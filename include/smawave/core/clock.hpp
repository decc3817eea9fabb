#pragma once
// The one CPU clock of the project: stats "cpu_s" is thread CPU time, "wall_s" wall time.
#include <ctime>

namespace smawave {

inline double thread_cpu_seconds() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

}  // namespace smawave
