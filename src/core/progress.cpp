#include "smawave/core/progress.hpp"

#include <atomic>
#include <cstdio>
#include <mutex>

#include "smawave/core/clock.hpp"

namespace smawave::progress {

namespace {

std::atomic<bool> g_on{false};
std::mutex g_mutex;
double g_start = 0.0, g_shown = 0.0;  // wall_seconds()
bool g_visible = false;

}  // namespace

void enable(bool on) noexcept {
  std::lock_guard<std::mutex> lock(g_mutex);
  g_on = on;
  g_start = g_shown = wall_seconds();
  g_visible = false;
}

bool enabled() noexcept { return g_on.load(std::memory_order_relaxed); }

void report(const char* solver, double t, double t_end, long steps, double step) noexcept {
  if (!g_on.load(std::memory_order_relaxed)) return;
  std::lock_guard<std::mutex> lock(g_mutex);
  const double now = wall_seconds();
  const double wall = now - g_start;
  if (wall < 1.0 || now - g_shown < 0.5) return;
  g_shown = now;
  const double frac = t_end > 0.0 ? t / t_end : 0.0;
  char eta[32] = "?";
  if (frac > 1e-3) std::snprintf(eta, sizeof eta, "%.0f s", wall * (1.0 - frac) / frac);
  std::fprintf(stderr, "\r%s: t = %.4g of %.4g ms (%3.0f%%), %ld steps, step %.3g s, %.1f s, about %s left   ", solver,
               t * 1e3, t_end * 1e3, 100.0 * frac, steps, step, wall, eta);
  std::fflush(stderr);
  g_visible = true;
}

void done() noexcept {
  std::lock_guard<std::mutex> lock(g_mutex);
  if (g_visible) std::fputc('\n', stderr);
  g_visible = false;
}

}  // namespace smawave::progress
