#pragma once
// The 1D MPM rod kernel (internal to src/rod/mpm): particles, background grid and one explicit
// step in the USL, USF or MUSL order (paper section 2.6, eqs. 47-62). See docs/mpm.md.
//
// Per step, with weights w_ip = S_i(x_p) and gradients g_ip = dS_i/dx at the particle positions
// of the start of the step:
//   P2G   m_i = sum_p m_p w_ip,  p_i = sum_p m_p v_p w_ip                         (47)
//         f_i = -sum_p V_p sigma_p g_ip + f_ext_i                                  (48), (51)
//   grid  v_i = p_i / m_i;  v_i^L = v_i + dt f_i / m_i;  node 0 fixed (v = 0)     (57)
//   G2P   v_p += dt sum_i w_ip (v_i^L - v_i) / dt  (FLIP);  x_p += dt sum_i w_ip v_i^L  (58), (59)
//   strain rate  eps_dot_p = sum_i g_ip v_i^*                                       (60)-(62)
// with v^* = v^L (USL), the velocities re-mapped from the updated particles (MUSL), or the
// velocities of the start of the step before the forces are computed (USF). The particle
// volume and half-length follow the stretch: V_p *= 1 + eps_dot dt.
//
// Strain measure (SolverOptions::mpm_strain): "reference" hands the point the engineering
// strain rate dv/dX = (V_p / V0_p) dv/dx (the small-strain model of section 3.1 and of the
// reference solution); "current" hands it dv/dx (eq. 61 literally, a logarithmic strain).
// Stress is force per (constant) area in both cases.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "shape.hpp"
#include "team.hpp"
#include "smawave/core/error.hpp"
#include "smawave/scene/scene.hpp"

namespace smawave::mpm {

// The update order and the loaded end's traction are the scene's own enums (MpmUpdate,
// MpmTraction; their names in rod/registry.hpp).
using Update = MpmUpdate;
using TractionMode = MpmTraction;

struct Particles {
  std::vector<double> X;      // m, reference position (from the fixed end)
  std::vector<double> x;      // m, current position
  std::vector<double> v;      // m/s
  std::vector<double> m;      // kg (per unit area times area)
  std::vector<double> V;      // m^3, current volume
  std::vector<double> V0;     // m^3, initial volume
  std::vector<double> l;      // m, current half-length (GIMP domain)
  std::vector<double> sigma;  // Pa
  std::vector<double> eps;    // strain in the chosen measure
  std::vector<double> q;      // Pa m^3, artificial viscous stress times V_p (0 unless switched on)
  std::size_t size() const noexcept { return X.size(); }
};

struct Grid {
  double h = 0.0, inv_h = 0.0;
  // mp: mass and momentum of node i at 2 i and 2 i + 1 (P2G adds both in one 16-byte operation).
  std::vector<double> mp, f, v, vL;
  std::size_t size() const noexcept { return f.size(); }
  double m(std::size_t i) const noexcept { return mp[2 * i]; }
  void resize(std::size_t n) {
    mp.resize(2 * n, 0.0);
    f.resize(n, 0.0);
    v.resize(n, 0.0);
    vL.resize(n, 0.0);
  }
};

// What the loaded end does in one step.
struct EndLoad {
  bool velocity = false;    // true: prescribed velocity; false: traction
  double force = 0.0;       // N, traction * area (traction mode), at mid-step
  double v_start = 0.0;     // m/s at t (velocity mode)
  double v_end = 0.0;       // m/s at t + dt (velocity mode)
};

struct StepReport {
  double work = 0.0;   // J, external work done in the step
  double v_max = 0.0;  // m/s, largest particle speed after the step
};

template <class Shape>
class Kernel {
 public:
  static constexpr int K = Shape::K;
  // Linear hats have no surface weights (point particles: the end lies beyond the last centre,
  // where a node can carry no mass at all): their surface mode is the layer rule of eq. (48).
  static constexpr bool has_surface = requires(double* w) { Shape::surface(0.0, 0.0, w); };
  // B-splines fold the ghost node beyond the fixed end into node 1 (extra mass there).
  static constexpr bool has_fold = requires(double* w, double* g) { Shape::fold_wall(w, g, w); };

  Kernel(Particles& P, Grid& G, Update order, TractionMode traction, double layer_X0,
         bool reference_strain)
      : P_(P), G_(G), order_(order), traction_(traction), ref_strain_(reference_strain) {
    // A rod stretched to four times its length has left any physical range of this model.
    max_end_ = 4.0 * end_position();
    x_min_ = 0.0;
    x_max_ = end_position();
    const std::size_t n = P_.size();
    i0_.resize(n);
    w_.resize(n * K);
    g_.resize(n * K);
    rate_.resize(n);
    inv_V0_.resize(n);
    for (std::size_t p = 0; p < n; ++p) inv_V0_[p] = 1.0 / P_.V0[p];
    // Skipping the particles at rest needs a start at rest.
    rest_end_ = n;
    for (std::size_t p = 0; p < n; ++p)
      if (P_.v[p] != 0.0 || P_.sigma[p] != 0.0 || P_.q[p] != 0.0) rest_end_ = 0;
    start_at_rest_ = rest_end_ == n;
    lo_ = n;
    if constexpr (has_fold) extra_.assign(n, 0.0);
    if constexpr (Shape::domains) {
      // Corner k is the left edge of particle k (k < n) and the loaded end (k = n).
      corner_.resize(n + 1);
      for (std::size_t p = 0; p < n; ++p) corner_[p] = P_.x[p] - P_.l[p];
      corner_[n] = end_position();
      area_ = P_.V[0] / (2.0 * P_.l[0]);
    }
    if (traction_ == TractionMode::layers || (traction_ == TractionMode::surface && !has_surface)) {
      double M = 0.0;
      for (std::size_t p = 0; p < n; ++p)
        if (P_.X[p] > layer_X0) M += P_.m[p];
      layer_share_.assign(n, 0.0);
      layer_first_ = n - 1;
      for (std::size_t p = n; p-- > 0;) {
        if (!(P_.X[p] > layer_X0)) break;
        layer_share_[p] = P_.m[p] / M;
        layer_first_ = p;
      }
    }
  }

  // Current position of the loaded end (m): the right edge of the last particle.
  double end_position() const noexcept { return P_.x.back() + P_.l.back(); }
  // Rightmost particle edge (m): the end, unless an unstable run has disordered the particles.
  double right_extent() const noexcept { return x_max_; }

  // The grid node nearest to the loaded end (initially the last node, x = L). It always carries
  // a good part of the last particle's mass (a weight >= 1/4 for two particles per cell), so a
  // force or a velocity put there never meets a nearly massless node.
  std::size_t end_node() const noexcept {
    const std::size_t j = static_cast<std::size_t>(std::lround(end_position() * G_.inv_h));
    return std::max<std::size_t>(j, 1);
  }

  // The first particle the passes take this step (a multiple of the stress pass's group of
  // blocks) and the lowest node any of them touches (two cells below the first one's edge).
  void set_window();

  // Nodes [0, active) can carry mass this step.
  std::size_t active_nodes() const noexcept {
    return static_cast<std::size_t>(std::max(x_max_, end_position()) * G_.inv_h) + 4;
  }

  // Threads of the particle passes (solver.threads): the same result for any number, bit for
  // bit (team.hpp). 1: no parallel region.
  void set_threads(int threads) { team_.set_threads(threads); }
  int threads() const noexcept { return team_.threads(); }
  // s, CPU time of the threads beyond the caller's, so far.
  double worker_cpu() const noexcept { return team_.worker_cpu(); }

  // One step from t to t + dt. law(p, eps_dot, dt, lane) updates P.sigma[p] (and any
  // constitutive state) given the strain rate in the chosen measure; `lane` is the calling
  // thread's index (law.lanes() of them, or one thread when the law has no lanes()).
  template <class Law>
  StepReport step(double t, double dt, const EndLoad& load, Law&& law) {
    require_in_range(t);
    const std::size_t nn = active_nodes();
    if (nn + 2 > G_.size()) G_.resize(nn + nn / 8 + 8);
    int T = 1;
    if constexpr (requires { law.lanes(); }) T = std::min(team_.threads(), law.lanes());
    // At least a block of the stress pass per lane.
    T = static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(T), std::max<std::size_t>(1, P_.size() / kBlock)));
    // A law's group of blocks stays on one lane (a batch).
    if constexpr (requires { law.block_group(); }) block_group_ = static_cast<std::size_t>(law.block_group());
    StepReport rep;
    set_window();
    vend_lo_ = end_node();
    vend_hi_ = nn;
    team_.run(T, [&](int lane, int lanes) { passes(lane, lanes, nn, dt, load, law, rep); });
    team_.rebalance(T);
    if constexpr (Shape::domains)
      if (order_ != Update::musl) move_corners(G_.v.data(), dt);
    active_updates_ += static_cast<double>(P_.size() - lo_);
    // The first particle that has left rest, by kRestTolerance of the largest speed so far (and
    // of the stress rho C v it carries); it never returns below.
    vmax_seen_ = std::max(vmax_seen_, rep.v_max);
    const double tv = kRestTolerance * vmax_seen_, ts = tv * P_.m[0] * inv_V0_[0] * C_;
    std::size_t p = lo_;
    while (p < rest_end_ && std::abs(P_.v[p]) <= tv && std::abs(P_.sigma[p]) <= ts && std::abs(P_.q[p]) <= ts * P_.V[p]) ++p;
    rest_end_ = p;
    return rep;
  }

  // Particles at rest (solver.mpm_skip_rest): the run starts at rest (every particle's velocity
  // and stress 0) and the load acts at the far end, so the particles [0, rest_end_) have not left
  // rest (by kRestTolerance: the explicit scheme's precursor runs ahead of the front, exponentially
  // small); the passes skip them, and the grid nodes only they touch, up to a margin (kRestMargin
  // particles, far beyond the cells a step can reach: the nodes the skipped particles share with
  // the processed ones carry no momentum or force worth a bit). The same result as processing
  // every particle up to round-off (tests/rod/mpm/test_mpm_rest.cpp; docs/mpm.md). Off: every
  // particle every step. Before the first step.
  void set_skip_rest(bool on) noexcept { rest_end_ = on && start_at_rest_ ? P_.size() : 0; }
  // Particle updates the passes made so far (particles x steps, less the skipped ones).
  double active_updates() const noexcept { return active_updates_; }

  // Artificial viscosity (von Neumann-Richtmyer with a linear term) with coefficients c_L, c_Q
  // and the bar speed C (m/s) of the stiffest phase. Off when both are 0.
  // c_E adds a linear term only for particles whose nodes include a local extremum of the grid
  // velocity (a new extremum is ringing: a monotone front has none), so that the ringing behind
  // a shock is damped without smearing the fronts.
  // c_X: times the law's martensite_at_rest(p) in [0, 1] (none for a law without it).
  void set_viscosity(double cL, double cQ, double C, double cE = 0.0, double cX = 0.0) noexcept {
    cL_ = cL;
    cQ_ = cQ;
    cE_ = cE;
    cX_ = cX;
    C_ = C;
    visc_ = cL > 0.0 || cQ > 0.0 || cE > 0.0 || cX > 0.0;
  }
  // J, work done against the artificial viscosity so far (dissipated by it).
  double viscous_work() const noexcept { return visc_work_; }

  // Particle velocity update v_p <- (1 - a) (v_p + sum w dv) + a sum w v^L: a = 0 is FLIP
  // (eq. 57), a = 1 is PIC (strongly dissipative); a small a damps particle-level noise.
  void set_pic_fraction(double a) noexcept { pic_ = a; }

  // Hourglass control of the tracked domains (MUSL): see corner_shifts(). 0 = off.
  void set_hourglass(double hg) noexcept { hg_ = hg; }

  // Strain rate (chosen measure) of the last step, per particle, and the largest |rate| over all
  // of them (taken per block in the stress pass: the quadratic viscosity's share of the stable step).
  const std::vector<double>& rates() const noexcept { return rate_; }
  double max_rate() const noexcept { return rate_max_; }

 private:
  // Every particle centre must lie in [0, max_end): a particle beyond the fixed end or far beyond
  // the loaded end (or a non-finite position) means the run has gone unstable.
  void require_in_range(double t) const {
    if (!(x_min_ >= 0.0 && x_max_ < max_end_ && end_position() >= 0.0 && end_position() < max_end_))
      throw SolverError("mpm", "step", 0, "PARTICLE_OUT_OF_RANGE", t,
                        "a particle left [0, " + std::to_string(max_end_) +
                            "] m (min x " + std::to_string(x_min_) + ", max x " +
                            std::to_string(x_max_) + "): the run is unstable");
  }

  void sync(int t, int T) noexcept { team_.sync(t, T); }
  // The particles of lane t of this step's lanes: a contiguous chunk.
  // (The particles at rest below lo_ are skipped: set_skip_rest().)
  std::pair<std::size_t, std::size_t> chunk(int t) const noexcept {
    const auto [a, b] = team_.share_range(t, team_.in_use(), P_.size() - lo_);
    return {lo_ + a, lo_ + b};
  }
  // The nodes [node_lo_, nn) of lane t of T: the grid loops' share.
  std::pair<std::size_t, std::size_t> nodes(int t, int T, std::size_t nn) const noexcept {
    const auto [a, b] = team_.share_range(t, T, nn - node_lo_);
    return {node_lo_ + a, node_lo_ + b};
  }
  void apply_deferred(int T) { team_.apply_deferred(T, G_.mp.data(), G_.f.data()); }

  // A node lighter than this carries no velocity (kg).
  double m_tiny() const noexcept { return 1e-12 * P_.m[0]; }
  // The grid velocity v = p / m and the updated v^L = v + dt f / m of a node of mass m (0 below
  // tiny): one expression each, which end_work() recomputes bit for bit.
  static double node_v(double m, double p, double tiny) noexcept { return m > tiny ? p / m : 0.0; }
  static double node_vL(double m, double v, double f, double dt, double tiny) noexcept {
    return m > tiny ? v + dt * f / m : 0.0;
  }
  // v_i = p_i / m_i on the nodes [a, b).
  void node_velocities(std::size_t a, std::size_t b, double* v) const noexcept {
    const double* mp = G_.mp.data();
    const double tiny = m_tiny();
    for (std::size_t i = a; i < b; ++i) v[i] = node_v(mp[2 * i], mp[2 * i + 1], tiny);
  }

  // The passes of one step on lane t of T (all lanes run this; lane 0 does the grid's serial
  // parts between barriers).
  template <class Law>
  void passes(int t, int T, std::size_t nn, double dt, const EndLoad& load, Law& law, StepReport& rep) {
    const bool usf = order_ == Update::usf;
    particles_to_grid(t, T, nn, usf, load);
    if (usf) {
      // USF: the stress first, from the velocities of the start of the step; then its force.
      stress_pass<false, false>(t, T, G_.v.data(), dt, law);
      if (team_.failed()) return;
      scatter<Scatter::force>(t);
      sync(t, T);
    }
    const bool musl = order_ == Update::musl;
    // The updated momenta are re-mapped for MUSL's strain rate and, with tracked domains, for
    // the corner velocities of every update order.
    const bool remap = musl || Shape::domains;
    grid_update(t, T, nn, dt, load, usf, remap);
    // G2P: FLIP velocity, positions with the grid velocity, and the re-map in the same pass.
    // With tracked domains the corners re-derive every centre and the extents after G2P, so
    // G2P's positions are dead, except with a velocity end, whose constraint of the re-mapped
    // velocities reads the end position and the extent in between.
    const bool positions = !Shape::domains || load.velocity;
    if (T == 1) {
      g2p_dispatch<true>(t, dt, remap, positions);
    } else {
      const double c0 = ticks();
      g2p_dispatch<false>(t, dt, remap, positions);
      team_.lane(t).busy += ticks() - c0;
    }
    sync(t, T);
    double* gv = G_.v.data();
    after_g2p(t, T, nn, dt, load, positions, remap, rep);
    // The domain corners move with the re-mapped velocities (for MUSL those of the strain rate),
    // not with v^L: at a node that the end of the rod has only just reached (mass ~ its overlap
    // squared, force ~ its overlap) v^L is large, and the end corner would take its share of it.
    // For MUSL the corners move in the stress pass (the same velocities, one pass fewer); for the
    // others after the step (move_corners()).
    // (The last pass: the end of the parallel region waits for every lane.)
    if (order_ == Update::usl) {
      stress_pass<false, false>(t, T, G_.vL.data(), dt, law, false);
    } else if (musl) {
      // Hourglass control needs the tracked domains (checked at load).
      if (Shape::domains && hg_ > 0.0)
        stress_pass<Shape::domains, Shape::domains>(t, T, gv, dt, law, false);
      else
        stress_pass<Shape::domains, false>(t, T, gv, dt, law, false);
    }
  }
  template <bool Single>
  void g2p_dispatch(int t, double dt, bool remap, bool positions) {
    if (pic_ > 0.0) {
      if (positions) grid_to_particles<true, true, Single>(t, dt, remap);
      else grid_to_particles<false, true, Single>(t, dt, remap);
    } else {
      if (positions) grid_to_particles<true, false, Single>(t, dt, remap);
      else grid_to_particles<false, false, Single>(t, dt, remap);
    }
  }

  // P2G: the grid cleared, the weights, the scatter of mass, momentum (and the internal force,
  // except USF); USF then the grid velocity with its end conditions (its stress pass reads them),
  // the other orders the external force (their velocities follow in grid_update()).
  void particles_to_grid(int t, int T, std::size_t nn, bool usf, const EndLoad& load);

  // The grid update on lane t (kernel_grid.hpp): the nodes' velocities and their end conditions
  // (USF: in P2G), the updated velocity v^L and its end conditions, the momenta cleared for G2P's
  // re-map; USF first its force's deferred shares and the external force.
  void grid_update(int t, int T, std::size_t nn, double dt, const EndLoad& load, bool usf, bool remap);
  // After G2P (kernel_grid.hpp): the lanes' extrema joined, the work of the end, the re-mapped grid
  // velocity (fixed end, velocity end).
  void after_g2p(int t, int T, std::size_t nn, double dt, const EndLoad& load, bool positions, bool remap,
                 StepReport& rep);
  // On lane t's nodes [a, b) of T lanes: node 0 fixed (lane 0) and, with a velocity end (a rigid
  // platen), the nodes [e0, na) from the end node on at `target` (lane 0 also below its nodes, the
  // last lane also above): each node by one lane.
  void fix_own(int t, int T, std::size_t a, std::size_t b, std::size_t e0, std::size_t na, double* v,
               const EndLoad& load, double target) const noexcept;

  // The weights and gradients of particle p at its position of the start of the step; its first node.
  [[gnu::always_inline]] int weights(std::size_t p) noexcept {
    double* w = &w_[p * K];
    double* g = &g_[p * K];
    int i0 = Shape::eval(P_.x[p], P_.l[p], G_.inv_h, w, g);
    if constexpr (has_fold) {
      double mass_extra = 0.0;
      if (i0 < 0) [[unlikely]]
        i0 = Shape::fold_wall(w, g, &mass_extra);
      extra_[p] = mass_extra;
    }
    i0_[p] = i0;
    return i0;
  }
  // Shapes that evaluate two particles at once (Gimp::eval_pair: the same values as eval()).
  static constexpr bool has_pair = requires(const double* x, double* w, int* i) { Shape::eval_pair(x, x, 0.0, w, w, i); };
  // The weights of the particles [lo, hi) about to be scattered, at p (in order): with a pair
  // shape the two of p and p + 1 when p is the first of a pair.
  [[gnu::always_inline]] void weights_at(std::size_t p, std::size_t lo, std::size_t hi) noexcept {
    if constexpr (has_pair) {
      if (((p - lo) & 1) == 0) {
        if (p + 1 < hi) Shape::eval_pair(&P_.x[p], &P_.l[p], G_.inv_h, &w_[p * K], &g_[p * K], &i0_[p]);
        else weights(p);
      }
    } else {
      weights(p);
    }
  }
  // P2G, part 1: the weights of lane t's particles (and the lane's highest node + 1).
  void p2g_weights(int t) {
    const auto [lo, hi] = chunk(t);
    std::size_t top = 0;
    for (std::size_t p = lo; p < hi; ++p) {
      weights_at(p, lo, hi);
      top = std::max(top, static_cast<std::size_t>(i0_[p] + K));
    }
    team_.lane(t).top = top;
  }

  // What a scatter adds to the grid per particle: mass and momentum (m_p w, m_p v_p w), the
  // internal force -(V_p sigma_p + q_p) g, or the re-mapped momentum of G2P.
  enum class Scatter { mass_momentum, mass_momentum_force, force };

  // P2G, part 2 (and USF's force) on lane t (kernel_passes.hpp).
  template <Scatter What, bool Weights = false>
  void scatter(int t);

  // The work of the end in the step, after G2P, from the grid of the update (kernel_grid.hpp).
  void end_work(double dt, const EndLoad& load, StepReport& rep) const noexcept;

  // G2P on lane t (kernel_passes.hpp).
  // Single: one lane (no lists). Not inlined: inlined into passes() the two-thread elastic rod of
  // 16000 particles took 178-213 ms instead of 166-200 (alternated runs, docs/perf/mpm.md session 11).
  template <bool Positions, bool Pic, bool Single>
  [[gnu::noinline]] void grid_to_particles(int t, double dt, bool remap);

  // The smallest centre and largest right edge of a lane's particles in the stress pass.
  struct Bounds {
    double xmin = std::numeric_limits<double>::infinity(), xmax = -std::numeric_limits<double>::infinity();
  };
  // The stress pass on lane t of T and its parts (kernel_passes.hpp).
  template <bool Corners, bool Hg, class Law>
  void stress_pass(int t, int T, const double* gv, double dt, Law& law, bool wait = true);
  template <bool Corners, bool Hg>
  void stress_prepare(int t, int T, const double* gv, double dt, std::size_t nb);
  template <bool Corners, bool Hg, class Law>
  void stress_block(int t, std::size_t blk, const double* gv, double dt, Law& law, Bounds& bd);
  // c_E on lane t of T: the largest velocity jump of its nodes, then (after every lane's) their extrema.
  void jump_max(int t, int T, const double* gv, std::size_t nn);
  void mark_extrema(int t, int T, const double* gv, std::size_t nn);
  // The linear viscosity coefficient of a particle whose first node is i0 (resting: its weight of
  // martensite at rest; ext: extremum_.data()): c_L plus the larger of c_E (next to an extremum of
  // the grid velocity) and c_X resting, so that the stable step bounds the extra term by max(c_E, c_X).
  [[gnu::always_inline]] double linear_viscosity(const unsigned char* ext, int i0, double resting) const noexcept {
    double extra = resting * cX_;
    if (cE_ > extra) {
      unsigned char any = 0;
      for (int k = 0; k < K; ++k) any |= ext[static_cast<std::size_t>(i0 + k)];
      if (any) extra = cE_;
    }
    return cL_ + extra;
  }
  // Hooke's law (Law::linear_elastic), tracked domains, no hourglass shifts: stress_block() on p and
  // p + 1 at once (kernel_passes.hpp); false (nothing written) if a corner is off the grid or no SSE2.
  [[gnu::always_inline]] inline bool hooke_pair(std::size_t p, const double* gv, double dt, double E, double last,
                                                double hC, double hhQ, double& c_left, double& visc, double& rmax,
                                                Bounds& bd) noexcept;
  template <bool Hg>
  double moved_corner(std::size_t c, const double* gv, double dt, double last) const noexcept;

  // Hourglass control of the tracked domains. A stress difference between two neighbouring
  // particles whose shared corner lies inside a cell is invisible to the grid (both have the same
  // weight gradients there), so nothing evens it out: behind a composite shock the two particles
  // of a cell keep different strains (the odd-even mode, docs/mpm.md). Each inner corner c (between
  // particles c - 1 and c) is shifted by hg times the displacement that would even out their
  // stresses with the stiffest modulus E = rho C^2, using the stress jump minus the local mean
  // gradient (s_{c+1} - s_{c-2}) / 3, so that a linear stress field is left alone, and only where
  // the stresses zigzag or spike (s_c - s_{c-1} of the opposite sign to a neighbouring difference,
  // by more than kHourglassTolerance of the largest stress, docs/mpm.md "The defaults"); the two
  // corners next to the ends use the plain jump. The shifts enter the strain rates handed to the
  // points (the domains and the strains stay consistent) and the stress power they take is counted
  // as dissipated with the viscosity's. The odd-even mode decays by 1 - (8/3) hg E_t / E per step.
  static constexpr double kHourglassTolerance = 5e-3, kZigzagLimit = 4.0;
  void stress_max(int t);  // the largest |stress| of lane t's particles (before corner_shifts())
  void corner_shifts(int t, int T);

  // A corner c moved with the hat-interpolated grid velocity gv; a corner outside the grid (an
  // unstable run, caught at the next step) holds still. `last`: cell_bound(). (The cell index is
  // an std::int64_t: double <-> std::size_t costs a dozen instructions each way before AVX-512.)
  [[gnu::always_inline]] double move_corner(double c, const double* gv, double dt, double last) const noexcept {
    const double s = c * G_.inv_h;
    if (!(s >= 0.0 && s < last)) [[unlikely]]
      return c;
    const std::int64_t i = static_cast<std::int64_t>(s);
    const double f = s - static_cast<double>(i);
    return c + dt * ((1.0 - f) * gv[i] + f * gv[i + 1]);
  }
  double cell_bound() const noexcept { return static_cast<double>(static_cast<std::int64_t>(G_.size() - 2)); }

  // Contiguous particle domains: each corner moves with the grid velocity gv interpolated by the
  // hats at the corner, and every particle is re-derived from its two corners (centre, half-length,
  // volume). Moving centres and half-lengths separately (x_p with the particle's GIMP-averaged
  // velocity, l_p with its strain rate) lets gaps and overlaps open between neighbouring domains;
  // nothing restores them and on Fig. 10 at 4000 cells they grew from 1e-3 h to detachment of the
  // loaded end within 0.15 ms (docs/mpm.md).
  void move_corners(const double* gv, double dt);
  // Particle p's centre, half-length and volume from its domain's corners a < b.
  [[gnu::always_inline]] void from_corners(std::size_t p, double a, double b) noexcept {
    P_.x[p] = 0.5 * (a + b);
    P_.l[p] = 0.5 * (b - a);
    P_.V[p] = area_ * (b - a);
  }

  // The external force of a traction F (N) on the grid's forces, and its nodes [ext_lo_, ext_hi_).
  void add_traction(double F);

  Particles& P_;
  Grid& G_;
  Team team_;  // the threads of a step (team.hpp)
  std::size_t block_group_ = 1;  // blocks of the stress pass that stay on one lane
  std::vector<double> newc_;   // moved corners of the stress pass (Shape::domains, MUSL)
  std::vector<double> block_visc_;  // J, viscous work of each block of the last stress pass
  std::vector<double> block_cost_;  // ticks of each block in the last stress passes (the lanes' split)
  std::vector<double> block_rate_;  // 1/s, largest |rate| of each block in the last stress pass
  double rate_max_ = 0.0;           // 1/s, the largest of them (max_rate())
  std::vector<double> extra_;  // fold_wall's extra node-1 mass weight per particle (has_fold)
  bool visc_ = false;
  double cL_ = 0.0, cQ_ = 0.0, cE_ = 0.0, cX_ = 0.0, C_ = 0.0, visc_work_ = 0.0;
  std::vector<unsigned char> extremum_;  // per grid node (c_E > 0 only)
  double hg_ = 0.0;                // hourglass control (tracked domains, MUSL): fraction of the shift
  std::vector<double> shift_;      // per corner, m (hg_ > 0 only)
  double pic_ = 0.0;       // PIC fraction of the particle velocity update (0: FLIP)
  double max_end_ = 0.0;  // m, the loaded end beyond this: SolverError
  double x_min_ = 0.0, x_max_ = 0.0;  // m, smallest centre and largest right edge, last step
  Update order_;
  TractionMode traction_;
  bool ref_strain_;
  std::vector<double> corner_;  // m, particle domain edges (Shape::domains only)
  double area_ = 0.0;           // m^2, V_p = area * domain length
  std::vector<int> i0_;
  std::vector<double> w_, g_, rate_, inv_V0_;
  std::vector<double> layer_share_;
  std::size_t layer_first_ = 0;
  std::size_t ext_lo_ = 0, ext_hi_ = 0;
  std::size_t vend_lo_ = 0, vend_hi_ = 0;  // a velocity end's nodes [end_node(), active_nodes()) of the update
  std::vector<double> ext_ = std::vector<double>(8, 0.0);  // external nodal forces [lo, hi)
  // Particles at rest (set_skip_rest()): [0, rest_end_) have never moved; the passes take
  // [lo_, n) and the grid loops [node_lo_, nn).
  static constexpr std::size_t kRestMargin = 64;
  static constexpr double kRestTolerance = 1e-30;
  double vmax_seen_ = 0.0;
  bool start_at_rest_ = true;
  std::size_t rest_end_ = 0, lo_ = 0, node_lo_ = 0;
  double active_updates_ = 0.0;
};

}  // namespace smawave::mpm

#include "kernel_passes.hpp"
#include "kernel_grid.hpp"
