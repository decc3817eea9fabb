#pragma once
// The constitutive laws of the MPM kernel's stress pass (internal to src/rod/mpm; kernel.hpp
// calls law(p, eps_dot, dt, lane), law.end_block(lane, block, dt), law.finish(dt), law.lanes(),
// law.block_group()):
// the inlined Hooke law of an elastic scene, and every point through the point integrator.
#include <algorithm>
#include <cstddef>
#include <vector>

#include "cell_mix.hpp"
#include "kernel.hpp"
#include "smawave/material/model.hpp"
#include "smawave/point/integrator.hpp"

namespace smawave::mpm {

// Hooke's law, inlined: the whole elastic scene never touches the model or an integrator.
struct HookeLaw {
  // The kernel's stress pass may take two particles at once (Kernel::hooke_pair): sigma += E e dt.
  static constexpr bool linear_elastic = true;
  double E;
  std::vector<double>& sigma;
  void operator()(std::size_t p, double eps_dot, double dt, int /*lane*/) noexcept { sigma[p] += E * eps_dot * dt; }
  static int lanes() noexcept { return 1 << 20; }  // no state of its own: any number of threads
};

// Every point through the point integrator; dissipation integrated with the trapezoidal rule
// over the steps in which the point flowed.
struct PointLaw {
  const Model1D& model;
  std::vector<State1D>& state;
  std::vector<PointHint>& hint;
  Particles& P;
  bool reference_volume;
  std::vector<double> D_prev, H_prev;  // W/m^3, rates at the end of each point's last step
  double dissipated = 0.0;   // J
  double hypoelastic = 0.0;  // J
  double E_max = 0.0;        // Pa, over the points after the step
  mpm::CellMix mix{};        // solver.mpm_cell_mix (cell_mix.hpp)
  // Per thread of the kernel (solver.threads): an integrator, the sums of its current block and
  // its largest modulus; end_block() files a block's sums, finish() adds the blocks in order:
  // the same totals for any number of threads. A cache line each: the sums are written on every
  // inelastic call.
  // Batched (solver.point_batch): operator() queues the point on its lane; at the end of each
  // group of batch_blocks blocks (128 particles; cvode-bdf 256) end_block() advances the group's
  // queue in one advance_batch() call of the group's own integrator (a batched solve carries its
  // step controller's history from call to call), from the group's batch step. The kernel gives
  // a group to one lane: the same result for any number of threads.
  struct alignas(64) Lane {
    PointIntegrator* integ = nullptr;
    double D = 0.0, H = 0.0, E_max = 0.0;
    std::vector<State1D*> queue_y{};
    std::vector<PointHint*> queue_h{};
    std::vector<double> queue_rate{}, queue_etr{}, queue_ep{};
    std::vector<std::size_t> queue_p{};
  };
  std::vector<Lane> lanes_{};
  std::vector<double> D_block{}, H_block{};  // J, per block of mpm::kBlock particles
  std::vector<double> M_block{};  // J, the cell mix's removed stored energy per block (mix_per_block())
  bool batch = false;
  // Blocks per batch group: 1 (128 particles); cvode-bdf 2. Measured (Fig. 10 at 2000 cells;
  // docs/perf/point.md, rounds 5 and 6): cvode-bdf in groups of 256 on two threads 5.50 -> 4.32 s
  // (the inelastic points sit in a few groups, a group on one thread) at the same error on the
  // 200-cell rod; in groups of 128 faster still (3.31 -> 2.73 s) but its rod error 5.2e-5 above
  // per point's 4.1e-5. With the groups dealt to the threads by cost (team.hpp, session 8), arkode-dirk in
  // groups of 512 / 256 / 128: 5.12 / 4.61 / 4.34 s on two threads, 8.64 / 8.24 / 7.88 s on one
  // (a group's step follows its worst point: smaller groups, fewer points held back), rod error
  // 4.40e-7 / 3.30e-7 / 2.90e-7 (per point 6.00e-7); arkode-erk 512 -> 128: 1.75 -> 1.37 s, 5.7e-7
  // / 5.9e-7 (per point 1.77e-6).
  std::size_t batch_blocks = 4;
  static std::size_t batch_blocks_for(PointMethod m) noexcept { return m == PointMethod::cvode_bdf ? 2 : 1; }
  std::vector<PointHint> group_hint{};  // the batch step of each group of blocks
  std::vector<PointIntegrator*> group_integ{};  // the integrator of each group
  // Blocks the kernel keeps on one lane (a batch group).
  int block_group() const noexcept { return batch ? static_cast<int>(batch_blocks) : 1; }
  // Inlined into the kernel's stress pass (the queueing is out of line): a call per point cost
  // ~20 instructions of register saves (callgrind, Fig. 10 at 500 cells).
  // The two branches repeat the point's lookups and record(): sharing them (tried) cost the
  // per-point path 0.25 % of a return-map run's instructions (Fig. 10, 500 cells).
  [[gnu::always_inline]] void operator()(std::size_t p, double eps_dot, double dt, int lane) {
    if (batch) [[unlikely]] {
      // An elastic point is advanced here, by its group's integrator's elastic trial (the one
      // advance_batch() would make), and never queued.
      State1D& y = state[p];
      const double etr = y.eps_tr, ep = y.eps_p;
      Lane& L = lanes_[static_cast<std::size_t>(lane)];
      if (group_integ[p / (kBlock * batch_blocks)]->elastic_call(y, eps_dot, dt)) {
        record(p, eps_dot, dt, etr, ep, L);
        return;
      }
      enqueue(L, p, eps_dot);
      return;
    }
    State1D& y = state[p];
    const double etr = y.eps_tr, ep = y.eps_p;
    Lane& L = lanes_[static_cast<std::size_t>(lane)];
    L.integ->advance(y, eps_dot, dt, &hint[p]);
    record(p, eps_dot, dt, etr, ep, L);
  }
  void end_block(int lane, std::size_t b, double dt) {
    Lane& L = lanes_[static_cast<std::size_t>(lane)];
    const bool group_end = (b + 1) % batch_blocks == 0 || b + 1 == D_block.size();
    if (group_end && !L.queue_p.empty()) advance_queue(L, b / batch_blocks, dt);
    D_block[b] = L.D;
    H_block[b] = L.H;
    L.D = L.H = 0.0;
    // The cell mix of this block's cells, on this block's thread, once all of them are updated
    // (batched: a group's points are updated at its end, its blocks on this thread in order, so
    // the group's blocks are mixed then): the same as mixing every cell after the pass (no cell
    // reads another's state), with its energy kept per block.
    if (mix_per_block() && (!batch || group_end)) {
      const std::size_t g0 = batch ? (b / batch_blocks) * batch_blocks : b;  // the first block to mix
      for (std::size_t k = g0; k <= b; ++k) {
        const std::size_t lo = k * kBlock, hi = std::min(state.size(), lo + kBlock);
        L.E_max = std::max(L.E_max, mix.apply_range(state, P.V, [this](std::size_t p) { return volume(p); }, P.sigma,
                                                    model, lo, hi, M_block[k]));
      }
    }
  }
  // The cell mix per block (its cells whole in a block): in end_block(); otherwise in finish().
  bool mix_per_block() const noexcept { return mix.on() && mix.whole_cells_in(kBlock); }
  // The kernel's threads for the stress pass: one per integrator.
  int lanes() const noexcept { return static_cast<int>(lanes_.size()); }
  [[gnu::noinline]] void enqueue(Lane& L, std::size_t p, double eps_dot) {
    State1D& y = state[p];
    L.queue_p.push_back(p);
    L.queue_y.push_back(&y);
    L.queue_h.push_back(&hint[p]);
    L.queue_rate.push_back(eps_dot);
    L.queue_etr.push_back(y.eps_tr);
    L.queue_ep.push_back(y.eps_p);
  }
  void finish(double /*dt*/) {
    for (std::size_t b = 0; b < D_block.size(); ++b) {
      dissipated += D_block[b];
      hypoelastic += H_block[b];
    }
    if (mix_per_block()) {
      for (double& m : M_block) {
        mix.dissipated += m;
        m = 0.0;
      }
    } else if (mix.on()) {
      E_max = std::max(E_max, mix.apply(state, P.V, [this](std::size_t p) { return volume(p); }, P.sigma, model));
    }
    for (const Lane& L : lanes_) E_max = std::max(E_max, L.E_max);
  }
  void advance_queue(Lane& L, std::size_t group, double dt) {
    group_integ[group]->advance_batch(L.queue_y.data(), L.queue_rate.data(), L.queue_h.data(), L.queue_y.size(), dt,
                           &group_hint[group]);
    for (std::size_t k = 0; k < L.queue_p.size(); ++k)
      record(L.queue_p[k], L.queue_rate[k], dt, L.queue_etr[k], L.queue_ep[k], L);
    L.queue_p.clear();
    L.queue_y.clear();
    L.queue_h.clear();
    L.queue_rate.clear();
    L.queue_etr.clear();
    L.queue_ep.clear();
  }
  double volume(std::size_t p) const { return reference_volume ? P.V0[p] : P.V[p]; }
  // Whether the points' common initial state stays as it is at zero strain rate (the elastic
  // trial passes and keeps the stress): the kernel may then skip the particles at rest.
  bool rest_is_still() const noexcept {
    if (state.empty()) return true;
    State1D y = state[0];
    double E = 0.0;
    return model.elastic_step(y, 0.0, 1e-9, E) && y.stress == state[0].stress;
  }
  // How far point p is martensite at rest, in [0, 1]: the kernel's c_X is this fraction of c_X.
  // 1 when fully transformed (|eps_tr| >= eps_m) and its last update did not flow; continuous in
  // the state, so that a tolerance's change of a point's result changes the viscosity by as
  // little (a flag flipped it by c_X: the Fig. 10 rod at rtol 1e-6 against 1e-10 then differed by
  // up to 2e-3 of the largest stress; 6.0e-7 with the weight, docs/mpm.md "Continuity"). It falls
  // linearly to 0 as |eps_tr| / eps_m goes from 1 to 1 - kRestSaturation and as the inelastic
  // share of the step's strain increment, (|d eps_tr| + |d eps_p|) / |eps_dot dt|, goes from 0 to
  // kRestFlow (1: Fig. 15 tension's plastic wave smeared out of the suite's band, -7.4 % against
  // MOL; 0.5: -1.5 %).
  static constexpr double kRestSaturation = 0.01, kRestFlow = 0.5;
  std::vector<double> rest_m_{};
  double martensite_at_rest(std::size_t p) const noexcept { return rest_m_[p]; }
  double rest_weight(const State1D& y, double etr, double ep, double eps_dot, double dt) const noexcept {
    const double sat = std::clamp((std::abs(y.eps_tr) / model.params().eps_m - (1.0 - kRestSaturation)) / kRestSaturation,
                                  0.0, 1.0);
    if (!(sat > 0.0)) return 0.0;
    const double flow = std::abs(y.eps_tr - etr) + std::abs(y.eps_p - ep), inc = std::abs(eps_dot) * dt;
    if (flow == 0.0) return sat;
    if (!(inc > 0.0)) return 0.0;
    return sat * std::clamp(1.0 - flow / (kRestFlow * inc), 0.0, 1.0);
  }
  // Into the lane's sums and largest modulus.
  void record(std::size_t p, double eps_dot, double dt, double etr, double ep, Lane& L) {
    const State1D& y = state[p];
    double D = 0.0, H = 0.0;
    if (y.eps_tr != etr || y.eps_p != ep) {
      // Trapezoidal rule; the start values are those of the end of the point's previous step
      // (the rates depend on eps_dot only through the thresholds, fixed at the nominal rate).
      const double vol = volume(p);
      model.energy_rates(y, eps_dot, D, H);
      L.D += 0.5 * (D_prev[p] + D) * dt * vol;
      L.H += 0.5 * (H_prev[p] + H) * dt * vol;
    }
    D_prev[p] = D;
    H_prev[p] = H;
    rest_m_[p] = rest_weight(y, etr, ep, eps_dot, dt);
    P.sigma[p] = y.stress;
    // The modulus depends on eps_tr only: every point's initial modulus is in E_max (all start
    // alike), so only a point whose eps_tr moved can raise it.
    if (y.eps_tr != etr) L.E_max = std::max(L.E_max, model.modulus(y));
  }
};

}  // namespace smawave::mpm
