#pragma once
// The threads of one MPM step (internal to src/rod/mpm; solver.threads, docs/mpm.md "Threads").
//
// Every pass of a step runs on T lanes (one OpenMP thread each; T = 1 runs without a parallel
// region). The result does not depend on T, bit for bit:
// - P2G, G2P's re-map and USF's force split the particles into T contiguous chunks. Lane t adds
//   its particles' shares to the nodes no lower lane touches; its shares to lower nodes wait in
//   its list (Deferred), which lane 0 adds after the lower lanes' sums, in lane order
//   (apply_deferred): each node's sum is in particle order, as on one thread.
// - The grid loops split the nodes; extrema (max, min) are exact in any order.
// - The stress pass goes in blocks of kBlock particles; the lanes take the blocks (in units of a
//   law's batch group) one unit at a time, the dearest in the last steps first (order_units), and
//   every sum of the pass (viscous work, the law's dissipation) is kept per block and added over
//   the blocks in order.
// An exception on a lane is kept (none may leave a parallel region), stops every lane at its next
// check and is rethrown by run(), the lowest lane's first: the failure of the first failing
// particle, as on one thread.
#include <omp.h>
#if defined(__x86_64__) || defined(__i386__)
#include <x86intrin.h>
#endif

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <utility>
#include <vector>

#include "smawave/core/clock.hpp"

namespace smawave::mpm {

// Particles per block of the stress pass (the unit of its sums and of its work sharing).
inline constexpr std::size_t kBlock = 128;

// A cheap monotone tick count for the stress pass's cost balance (the time stamp counter on x86).
inline double ticks() noexcept {
#if defined(__x86_64__) || defined(__i386__)
  return static_cast<double>(__rdtsc());
#else
  return 1e9 * wall_seconds();
#endif
}

// A share of a scatter to a node below the lane's own (applied by lane 0 in lane order).
struct Deferred {
  enum class Kind : unsigned char { mass_momentum, mass_momentum_force, mass, force, momentum };
  std::size_t node;
  double m, p, f;
  Kind kind;
};

// Per thread of a step: its deferred shares, the nodes below its own, its partial extrema, its
// blocks of the stress pass, its CPU time and its failure. A cache line of its own.
struct alignas(64) Lane {
  std::vector<Deferred> list;
  std::size_t below = 0;  // nodes [0, below) are lower lanes' (their shares go to list)
  std::size_t top = 0;    // highest node + 1 of the lane's particles
  double vmax = 0.0, xmin = 0.0, xmax = 0.0, dmax = 0.0, smax = 0.0;
  double cpu = 0.0;  // s, thread CPU time of lanes 1.. (lane 0 is the caller's thread)
  std::exception_ptr error;
};

class Team {
 public:
  void set_threads(int threads) {
    threads_ = std::max(1, threads);
    lanes_.assign(static_cast<std::size_t>(threads_), Lane{});
  }
  int threads() const noexcept { return threads_; }
  // Lanes of the current step.
  int in_use() const noexcept { return in_use_; }
  Lane& lane(int t) noexcept { return lanes_[static_cast<std::size_t>(t)]; }
  const Lane& lane(int t) const noexcept { return lanes_[static_cast<std::size_t>(t)]; }
  // s, CPU time of the threads beyond the caller's, so far.
  double worker_cpu() const noexcept {
    double c = 0.0;
    for (const Lane& L : lanes_) c += L.cpu;
    return c;
  }

  // Runs body(t, T) on T lanes (at most threads()), then rethrows the first failure.
  template <class Body>
  void run(int T, Body&& body) {
    T = std::clamp(T, 1, threads_);
    in_use_ = T;
    failed_.store(false, std::memory_order_relaxed);
    for (int l = 0; l < T; ++l) lane(l).error = nullptr;
    if (T == 1) {
      body(0, 1);
    } else {
#pragma omp parallel num_threads(T)
      {
        const int t = omp_get_thread_num();
        const double c0 = t > 0 ? thread_cpu_seconds() : 0.0;
        body(t, T);
        if (t > 0) lane(t).cpu += thread_cpu_seconds() - c0;
      }
    }
    for (int l = 0; l < T; ++l)
      if (lane(l).error) std::rethrow_exception(lane(l).error);
  }

  // Items [0, N) of lane t of T: a contiguous range.
  static std::pair<std::size_t, std::size_t> range(int t, int T, std::size_t N) noexcept {
    const std::size_t tt = static_cast<std::size_t>(t), TT = static_cast<std::size_t>(T);
    return {N * tt / TT, N * (tt + 1) / TT};
  }
  // Every lane waits for the others (a no-op on one thread).
  static void sync(int T) {
    if (T > 1) {
#pragma omp barrier
    }
  }
  bool failed() const noexcept { return failed_.load(std::memory_order_relaxed); }
  // Runs f on lane t; an exception is kept for run() and stops every lane at its next check.
  template <class F>
  void guarded(int t, F&& f) {
    try {
      f();
    } catch (...) {
      lane(t).error = std::current_exception();
      failed_.store(true, std::memory_order_relaxed);
    }
  }

  // Lane t before its scatter: below = the highest node + 1 of the lower lanes; the list cleared.
  std::size_t begin_scatter(int t) {
    Lane& L = lane(t);
    L.below = 0;
    for (int s = 0; s < t; ++s) L.below = std::max(L.below, lane(s).top);
    L.list.clear();
    return L.below;
  }
  // Lane 0, after a scatter: the lists of lanes 1.. in lane order.
  void apply_deferred(int T, double* gm, double* gp, double* gf) {
    using K = Deferred::Kind;
    for (int l = 1; l < T; ++l) {
      for (const Deferred& d : lane(l).list) {
        switch (d.kind) {
          case K::mass_momentum: gm[d.node] += d.m; gp[d.node] += d.p; break;
          case K::mass_momentum_force: gm[d.node] += d.m; gp[d.node] += d.p; gf[d.node] += d.f; break;
          case K::mass: gm[d.node] += d.m; break;
          case K::force: gf[d.node] += d.f; break;
          case K::momentum: gp[d.node] += d.p; break;
        }
      }
      lane(l).list.clear();
    }
  }

  // Lane 0, before a stress pass on T lanes: the blocks [first, end) in units of `align` blocks
  // (first is a multiple of it; a batch group is a unit), ordered by their cost (the smoothed
  // ticks per block of the last passes), the dearest first; the lanes then take the units in this
  // order, each the next one not yet taken when it is free (next_unit()): the dearest go first
  // and the cheap ones even out the lanes' totals at the end, whatever the estimate's error (a
  // deal fixed before the pass by the estimate left ~4 % of a two-thread Fig. 10 run's samples
  // spinning at the pass's barriers, perf). A unit's blocks go in a row, in order. The result
  // does not depend on who takes what (every sum of the pass is per block).
  void order_units(int T, const std::vector<double>& cost, std::size_t align = 1, std::size_t first = 0) {
    if (T == 1) return;
    const std::size_t nb = cost.size();
    align_ = std::max<std::size_t>(1, align);
    nb_ = nb;
    units_.clear();
    for (std::size_t b = first; b < nb; b += align_) {
      double c = 0.0;
      for (std::size_t k = b; k < std::min(nb, b + align_); ++k) c += cost[k];
      units_.push_back({c, b});
    }
    std::sort(units_.begin(), units_.end(), [](const Unit& x, const Unit& y) {
      return x.cost > y.cost || (x.cost == y.cost && x.first < y.first);
    });
    next_.store(0, std::memory_order_relaxed);
  }
  // The blocks of the next unit not yet taken, as [begin, end); empty when none is left.
  std::pair<std::size_t, std::size_t> next_unit() noexcept {
    const std::size_t u = next_.fetch_add(1, std::memory_order_relaxed);
    if (u >= units_.size()) return {0, 0};
    const std::size_t b = units_[u].first;
    return {b, std::min(nb_, b + align_)};
  }

 private:
  struct Unit {
    double cost;
    std::size_t first;
  };
  std::vector<Unit> units_;  // the units of the stress pass, dearest first (order_units)
  std::size_t align_ = 1, nb_ = 0;
  std::atomic<std::size_t> next_{0};  // the next unit to take
  int threads_ = 1, in_use_ = 1;
  std::vector<Lane> lanes_ = std::vector<Lane>(1);
  std::atomic<bool> failed_{false};
};

}  // namespace smawave::mpm
