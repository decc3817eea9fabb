#pragma once
// The threads of one MPM step (internal to src/rod/mpm; solver.threads, docs/mpm.md "Threads").
//
// Every pass of a step runs on T lanes (the caller's thread and T - 1 workers of the run; T = 1
// runs on the caller's alone). The result does not depend on T, bit for bit:
// - P2G, G2P's re-map and USF's force split the particles into T contiguous chunks, sized by the
//   lanes' measured speeds (rebalance(); the grid loops' nodes likewise). Lane t adds
//   its particles' shares to the nodes no lower lane touches; its shares to lower nodes wait in
//   its list (Deferred), which lane 0 adds after the lower lanes' sums, in lane order
//   (apply_deferred): each node's sum is in particle order, as on one thread.
// - The grid loops split the nodes; extrema (max, min) are exact in any order.
// - The stress pass goes in blocks of kBlock particles; the lanes take the blocks (in units of a
//   law's batch group) one unit at a time, each its own run first, then the others' (plan_units), and
//   every sum of the pass (viscous work, the law's dissipation) is kept per block and added over
//   the blocks in order.
// An exception on a lane is kept (none may leave a worker), stops every lane at its next
// check and is rethrown by run(), the lowest lane's first: the failure of the first failing
// particle, as on one thread.
#if defined(__x86_64__) || defined(__i386__)
#include <x86intrin.h>
#endif

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <memory>
#include <thread>
#include <type_traits>
#include <utility>
#include <vector>

#include "smawave/core/clock.hpp"

namespace smawave::mpm {

// Particles per block of the stress pass (the unit of its sums and of its work sharing).
inline constexpr std::size_t kBlock = 128;

// A cheap monotone tick count for the stress pass's cost balance and the lanes' speeds (the time
// stamp counter on x86).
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
  double busy = 0.0;  // ticks in the chunked particle passes (P2G, G2P) of the step (rebalance())
  std::size_t items = 0;  // particles of its chunk in the step
  std::exception_ptr error;
};

class Team {
 public:
  Team() = default;
  Team(const Team&) = delete;
  Team& operator=(const Team&) = delete;
  ~Team() { stop_workers(); }

  // threads - 1 worker threads, started here and kept for the run: each waits for the next
  // step's job on the generation go_ (spinning, then asleep) and joins the caller's lane 0 for it.
  // (An OpenMP parallel region per step cost 2.8 us to open and close, a libgomp barrier 1.3 us,
  // on the 2-core machine; docs/perf/mpm.md, session 10.)
  void set_threads(int threads) {
    stop_workers();
    threads_ = std::max(1, threads);
    lanes_.assign(static_cast<std::size_t>(threads_), Lane{});
    spans_ = std::make_unique<Span[]>(static_cast<std::size_t>(threads_));
    epochs_ = std::make_unique<Epoch[]>(static_cast<std::size_t>(threads_));
    stop_ = false;
    const unsigned now = go_.load(std::memory_order_relaxed);
    for (int l = 1; l < threads_; ++l) workers_.emplace_back([this, l, now] { work(l, now); });
  }
  int threads() const noexcept { return threads_; }
  // Lanes of the current step.
  int in_use() const noexcept { return in_use_; }
  Lane& lane(int t) noexcept { return lanes_[static_cast<std::size_t>(t)]; }
  const Lane& lane(int t) const noexcept { return lanes_[static_cast<std::size_t>(t)]; }
  // s, CPU time of the threads beyond the caller's in their jobs, so far.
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
      job_ = [](void* b, int t, int lanes) { (*static_cast<std::remove_reference_t<Body>*>(b))(t, lanes); };
      job_body_ = &body;
      job_lanes_ = T;
      // Lane 0 is in every job: its epoch is the largest.
      job_epoch_ = epochs_[0].v.load(std::memory_order_relaxed);
      go_.fetch_add(1, std::memory_order_release);
      go_.notify_all();
      guarded(0, [&] { body(0, T); });
      sync(0, T);  // every lane's job done (the workers' writes visible here)
    }
    for (int l = 0; l < T; ++l)
      if (lane(l).error) std::rethrow_exception(lane(l).error);
  }

  // Items [0, N) of lane t of T: a contiguous range.
  static std::pair<std::size_t, std::size_t> range(int t, int T, std::size_t N) noexcept {
    const std::size_t tt = static_cast<std::size_t>(t), TT = static_cast<std::size_t>(T);
    return {N * tt / TT, N * (tt + 1) / TT};
  }
  // The same cut by the lanes' shares (rebalance()): equal at first.
  std::pair<std::size_t, std::size_t> share_range(int t, int T, std::size_t N) const noexcept {
    if (T != share_lanes_) return range(t, T, N);
    auto cut = [&](int k) {
      return k >= T ? N : std::min(N, static_cast<std::size_t>(static_cast<double>(N) * cum_[static_cast<std::size_t>(k)]));
    };
    return {cut(t), cut(t + 1)};
  }
  // After a step on T lanes: the shares of the particles (and nodes) of the next steps follow the
  // lanes' speeds in the chunked passes (particles per busy tick), smoothed. The two cores of this
  // machine run alike at some hours; at others one is ~20 % slower (two one-thread runs side by
  // side: 1.30 and 1.58 s), and equal shares left the other waiting at every barrier
  // (docs/perf/mpm.md, session 10). The result does not depend on the shares.
  void rebalance(int T) {
    if (T < 2) return;
    if (share_lanes_ != T) {
      share_.assign(static_cast<std::size_t>(T), 1.0 / T);
      share_lanes_ = T;
    } else {
      auto speed = [&](int l) { return static_cast<double>(lane(l).items) / lane(l).busy; };
      double sum = 0.0;
      for (int l = 0; l < T; ++l) {
        if (!(lane(l).busy > 0.0) || lane(l).items == 0) return;  // nothing measured: keep the shares
        sum += speed(l);
      }
      for (int l = 0; l < T; ++l) {
        double& sh = share_[static_cast<std::size_t>(l)];
        sh = std::clamp(0.5 * sh + 0.5 * speed(l) / sum, 0.25 / T, 4.0 / T);
      }
    }
    cum_.assign(static_cast<std::size_t>(T) + 1, 0.0);
    double total = 0.0;
    for (double sh : share_) total += sh;
    for (int l = 0; l < T; ++l) cum_[static_cast<std::size_t>(l) + 1] = cum_[static_cast<std::size_t>(l)] + share_[static_cast<std::size_t>(l)] / total;
    for (int l = 0; l < T; ++l) lane(l).busy = 0.0;
  }
  // Lane t waits for the other lanes of T (a no-op on one thread). Each lane counts its barriers
  // in an epoch on a cache line of its own: it moves its epoch on, then waits until every other
  // lane's has come as far, spinning for a while (a step's passes are microseconds apart), then
  // asleep (C++20 atomic wait: a futex), so that an oversubscribed machine does not burn the time
  // slices the late lane needs. Each lane writes only its own line and reads the others' (session
  // 10's barrier had every lane write a shared counter). In a tight loop 0.07-0.48 us per barrier
  // of two threads on this machine (BM_team_barrier); inside a step, when its cores meet slowly,
  // the waiting lane leaves ~1.2 us after the last one arrives (docs/perf/mpm.md, session 11).
  // (A lane that sat out a job takes the job's starting epoch when it joins one: run().)
  void sync(int t, int T) noexcept {
    if (T <= 1) return;
    std::atomic<unsigned>& mine = epochs_[static_cast<std::size_t>(t)].v;
    const unsigned e = mine.load(std::memory_order_relaxed) + 1;
    mine.store(e, std::memory_order_release);
    mine.notify_all();
    for (int l = 0; l < T; ++l)
      if (l != t) wait_reach(epochs_[static_cast<std::size_t>(l)].v, e);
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
  // (gmp: mass and momentum of node i at 2 i, 2 i + 1.)
  void apply_deferred(int T, double* gmp, double* gf) {
    using K = Deferred::Kind;
    double* gm = gmp;
    double* gp = gmp + 1;
    for (int l = 1; l < T; ++l) {
      for (const Deferred& d : lane(l).list) {
        switch (d.kind) {
          case K::mass_momentum: gm[2 * d.node] += d.m; gp[2 * d.node] += d.p; break;
          case K::mass_momentum_force: gm[2 * d.node] += d.m; gp[2 * d.node] += d.p; gf[d.node] += d.f; break;
          case K::mass: gm[2 * d.node] += d.m; break;
          case K::force: gf[d.node] += d.f; break;
          case K::momentum: gp[2 * d.node] += d.p; break;
        }
      }
      lane(l).list.clear();
    }
  }

  // Lane 0, before a stress pass on T lanes: the blocks [first, nb) in units of `align` blocks
  // (first is a multiple of it; a batch group is a unit). Lane t owns a contiguous run of units,
  // the runs cut where the blocks' costs (the smoothed ticks per block of the last passes) sum to
  // equal shares; it takes its own units from the bottom up, then, when it has none left, the
  // other lanes' from their top down, each unit once: a lane's blocks stay on its core from step
  // to step (their particles' and points' data in its cache) and the error of the estimate evens
  // out at the end. (Session 9 dealt the units dearest first to whichever lane was free: every
  // step moved most blocks' data between the cores, and the elastic rod ran no faster on two
  // threads than on one; docs/perf/mpm.md, session 10.) A unit's blocks go in a row, in order.
  // The units not yet taken of lane t are the span [next, end) in one atomic word on the lane's
  // own cache line: the owner moves next up, a thief moves end down, so a unit is taken once and
  // the owner's takes stay on its core. (A flag per unit, all in one line, moved that line between
  // the cores at every take: ~0.3 us each when the cores meet slowly, a block of the elastic rod
  // being ~2.5 us; docs/perf/mpm.md, session 11.) The result does not depend on who takes what
  // (every sum of the pass is per block).
  void plan_units(int T, const std::vector<double>& cost, std::size_t align = 1, std::size_t first = 0) {
    if (T == 1) return;
    const std::size_t nb = cost.size();
    align_ = std::max<std::size_t>(1, align);
    nb_ = nb;
    first_ = first;
    const std::size_t nu = first < nb ? (nb - first + align_ - 1) / align_ : 0;
    double total = 0.0;
    for (std::size_t b = first; b < nb; ++b) total += cost[b];
    std::size_t u = 0;
    double sum = 0.0;
    for (int l = 0; l < T; ++l) {
      const std::size_t begin = u;
      const double goal = total * static_cast<double>(l + 1) / static_cast<double>(T);
      while (u < nu && (l + 1 == T || sum < goal)) {
        const std::size_t b = first + u * align_;
        double c = 0.0;
        for (std::size_t k = b; k < std::min(nb, b + align_); ++k) c += cost[k];
        // (The unit goes to the lane whose share it ends closer to.)
        if (l + 1 < T && sum + 0.5 * c > goal) break;
        sum += c;
        ++u;
      }
      // (Published to the other lanes by the barrier before the pass.)
      spans_[static_cast<std::size_t>(l)].v.store(pack(begin, u), std::memory_order_relaxed);
    }
    T_ = T;
  }
  // Lane t's next unit (its own, then another lane's), as blocks [begin, end); empty when none is left.
  std::pair<std::size_t, std::size_t> next_unit(int t) noexcept {
    std::atomic<std::uint64_t>& own = spans_[static_cast<std::size_t>(t)].v;
    std::uint64_t w = own.load(std::memory_order_relaxed);
    while (next_of(w) < end_of(w))
      if (own.compare_exchange_weak(w, pack(next_of(w) + 1, end_of(w)), std::memory_order_relaxed)) return blocks(next_of(w));
    for (int k = 1; k < T_; ++k) {
      std::atomic<std::uint64_t>& v = spans_[static_cast<std::size_t>((t + k) % T_)].v;
      w = v.load(std::memory_order_relaxed);
      while (next_of(w) < end_of(w))
        if (v.compare_exchange_weak(w, pack(next_of(w), end_of(w) - 1), std::memory_order_relaxed)) return blocks(end_of(w) - 1);
    }
    return {0, 0};
  }

 private:
  // Worker l: each new generation of go_ is a job (or the stop); lanes beyond the job's wait.
  void work(int l, unsigned seen) {
    for (;;) {
      wait_change(go_, seen);
      seen = go_.load(std::memory_order_acquire);
      if (stop_.load(std::memory_order_acquire)) return;
      const int T = job_lanes_;
      if (l >= T) continue;
      // (Nobody waits on this lane's epoch between jobs; it only moves forward.)
      epochs_[static_cast<std::size_t>(l)].v.store(job_epoch_, std::memory_order_relaxed);
      const double c0 = thread_cpu_seconds();
      guarded(l, [&] { job_(job_body_, l, T); });
      lane(l).cpu += thread_cpu_seconds() - c0;
      sync(l, T);
    }
  }
  void stop_workers() {
    stop_.store(true, std::memory_order_release);
    go_.fetch_add(1, std::memory_order_release);
    go_.notify_all();
    for (std::thread& w : workers_) w.join();
    workers_.clear();
  }
  // Until done(a's value): spinning kSpins times, then asleep (a futex).
  template <class Done>
  static void wait_until(const std::atomic<unsigned>& a, Done&& done) noexcept {
    unsigned v = a.load(std::memory_order_acquire);
    for (int i = 0; i < kSpins && !done(v); ++i) {
      pause();
      v = a.load(std::memory_order_acquire);
    }
    while (!done(v)) {
      a.wait(v, std::memory_order_acquire);
      v = a.load(std::memory_order_acquire);
    }
  }
  // Until a differs from `old`.
  static void wait_change(const std::atomic<unsigned>& a, unsigned old) noexcept {
    wait_until(a, [old](unsigned v) { return v != old; });
  }
  // Until a has reached e (wrapping: the difference as signed).
  static void wait_reach(const std::atomic<unsigned>& a, unsigned e) noexcept {
    wait_until(a, [e](unsigned v) { return static_cast<int>(v - e) >= 0; });
  }
  static constexpr int kSpins = 4000;
  static void pause() noexcept {
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#endif
  }
  // A lane's span of units [next, end): next in the high half of the word, end in the low.
  static std::uint64_t pack(std::size_t next, std::size_t end) noexcept {
    return (static_cast<std::uint64_t>(next) << 32) | static_cast<std::uint64_t>(end);
  }
  static std::size_t next_of(std::uint64_t w) noexcept { return static_cast<std::size_t>(w >> 32); }
  static std::size_t end_of(std::uint64_t w) noexcept { return static_cast<std::size_t>(w & 0xffffffffu); }
  std::pair<std::size_t, std::size_t> blocks(std::size_t u) const noexcept {
    const std::size_t b = first_ + u * align_;
    return {b, std::min(nb_, b + align_)};
  }
  struct alignas(64) Span {
    std::atomic<std::uint64_t> v{0};
  };
  std::unique_ptr<Span[]> spans_ = std::make_unique<Span[]>(1);  // per lane (plan_units)
  std::size_t align_ = 1, nb_ = 0, first_ = 0;
  int T_ = 1;
  std::vector<double> share_, cum_;  // the lanes' shares and their running sums (rebalance())
  int share_lanes_ = 0;
  int threads_ = 1, in_use_ = 1;
  std::vector<Lane> lanes_ = std::vector<Lane>(1);
  std::atomic<bool> failed_{false};
  struct alignas(64) Epoch {
    std::atomic<unsigned> v{0};
  };
  std::unique_ptr<Epoch[]> epochs_ = std::make_unique<Epoch[]>(1);  // per lane: its barriers so far (sync)
  unsigned job_epoch_ = 0;  // lane 0's epoch at the start of the current job
  // The workers and the current job (run()): set before go_ moves on, read after.
  std::vector<std::thread> workers_;
  alignas(64) std::atomic<unsigned> go_{0};
  std::atomic<bool> stop_{false};
  void (*job_)(void*, int, int) = nullptr;
  void* job_body_ = nullptr;
  int job_lanes_ = 1;
};

}  // namespace smawave::mpm
