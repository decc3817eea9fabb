#pragma once
// The clocks of the project, one of each: thread CPU time (thread_cpu_seconds, CLOCK_THREAD_CPUTIME_ID)
// and wall time (wall_seconds, std::chrono::steady_clock). Every solver's statistics name them
// the same way: stats "cpu_s" is the thread CPU time of the run, "wall_s" its wall time
// (RunClock::write). A run executes on one thread (a task pool runs whole runs, never parts of
// one), so the thread CPU time is the run's CPU time; the one exception, an MPM run with
// solver.threads > 1, adds its other threads' CPU time to cpu_s (src/rod/mpm).
#include <chrono>
#include <ctime>
#include <map>
#include <string>

namespace smawave {

inline double thread_cpu_seconds() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// Seconds of a monotonic wall clock since an arbitrary origin (differences only).
inline double wall_seconds() noexcept {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// Both clocks from construction on: cpu() thread CPU seconds, wall() wall seconds.
class RunClock {
 public:
  RunClock() noexcept : wall0_(wall_seconds()), cpu0_(thread_cpu_seconds()) {}
  double cpu() const noexcept { return thread_cpu_seconds() - cpu0_; }
  double wall() const noexcept { return wall_seconds() - wall0_; }
  // stats["cpu_s"] = cpu(), stats["wall_s"] = wall(); returns the CPU seconds written.
  double write(std::map<std::string, double>& stats) const {
    const double c = cpu();
    stats["cpu_s"] = c;
    stats["wall_s"] = wall();
    return c;
  }

 private:
  double wall0_, cpu0_;
};

}  // namespace smawave
