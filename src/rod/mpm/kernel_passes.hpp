#pragma once
// The passes of the MPM kernel (kernel.hpp): P2G, G2P and the stress pass on the lanes of a step
// (team.hpp), the hourglass shifts, the corners' motion, the traction and the window of particles
// not at rest. Included by kernel.hpp only.

namespace smawave::mpm {

// P2G on lane t of T (kernel.hpp).
template <class Shape>
void Kernel<Shape>::particles_to_grid(int t, int T, std::size_t nn, bool usf, const EndLoad& load) {
  {
    const auto [a, b] = nodes(t, T, nn);
    std::fill(G_.mp.begin() + 2 * a, G_.mp.begin() + 2 * b, 0.0);
    std::fill(G_.f.begin() + a, G_.f.begin() + b, 0.0);
  }
  if (T == 1) {
    if (usf) scatter<Scatter::mass_momentum, true>(t);
    else scatter<Scatter::mass_momentum_force, true>(t);
  } else {
    const double c0 = ticks();
    p2g_weights(t);
    Lane& L = team_.lane(t);
    L.busy += ticks() - c0;
    sync(t, T);
    const double c1 = ticks();
    if (usf) scatter<Scatter::mass_momentum>(t);
    else scatter<Scatter::mass_momentum_force>(t);
    L.busy += ticks() - c1;
    const auto [lo, hi] = chunk(t);
    L.items = hi - lo;
    sync(t, T);
    if (t == 0) apply_deferred(T);
  }
  if (usf) {
    sync(t, T);
    const auto [a, b] = nodes(t, T, nn);
    node_velocities(a, b, G_.v.data());
    fix_own(t, T, a, b, vend_lo_, vend_hi_, G_.v.data(), load, load.v_start);
  } else if (t == 0 && !load.velocity) {
    // The external force on the nodes' sums (grid_update() reads it with their velocities).
    add_traction(load.force);
  }
  sync(t, T);
}

// P2G, part 2 (and USF's force) on lane t: its shares to the nodes below its own wait in its
// list (team.hpp). Weights: part 1 in the same pass, on the only lane (no lists).
template <class Shape>
template <typename Kernel<Shape>::Scatter What, bool Weights>
void Kernel<Shape>::scatter(int t) {
  const auto [lo, hi] = chunk(t);
  const std::size_t below = Weights ? 0 : team_.begin_scatter(t);
  std::vector<Deferred>& list = team_.lane(t).list;
  double* gm = G_.mp.data();  // node j's mass at gm[2 j], its momentum at gm[2 j + 1] (Grid)
  double* gf = G_.f.data();
  constexpr Deferred::Kind kind = What == Scatter::mass_momentum ? Deferred::Kind::mass_momentum
                                  : What == Scatter::force        ? Deferred::Kind::force
                                                                  : Deferred::Kind::mass_momentum_force;
  for (std::size_t p = lo; p < hi; ++p) {
    if constexpr (Weights) weights_at(p, lo, hi);
    const double* w = &w_[p * K];
    const double* g = &g_[p * K];
    const std::size_t j0 = static_cast<std::size_t>(i0_[p]);
    const double mp = P_.m[p], mv = mp * P_.v[p], vs = -(P_.V[p] * P_.sigma[p] + P_.q[p]);
    if (Weights || j0 >= below) [[likely]] {
      for (int k = 0; k < K; ++k) {
        if constexpr (What != Scatter::force) {
#if defined(__SSE2__)
          // m += mp w, p += mv w in one 16-byte operation (the same two products and sums).
          double* c = gm + 2 * (j0 + k);
          _mm_storeu_pd(c, _mm_add_pd(_mm_loadu_pd(c), _mm_mul_pd(_mm_set_pd(mv, mp), _mm_set1_pd(w[k]))));
#else
          gm[2 * (j0 + k)] += mp * w[k];
          gm[2 * (j0 + k) + 1] += mv * w[k];
#endif
        }
        if constexpr (What != Scatter::mass_momentum) gf[j0 + k] += vs * g[k];
      }
    } else {
      for (int k = 0; k < K; ++k) {
        const std::size_t j = j0 + k;
        const double dm = What != Scatter::force ? mp * w[k] : 0.0;
        const double dp = What != Scatter::force ? mv * w[k] : 0.0;
        const double df = What != Scatter::mass_momentum ? vs * g[k] : 0.0;
        if (j < below) {
          list.push_back({j, dm, dp, df, kind});
        } else {
          if constexpr (What != Scatter::force) {
            gm[2 * j] += dm;
            gm[2 * j + 1] += dp;
          }
          if constexpr (What != Scatter::mass_momentum) gf[j] += df;
        }
      }
    }
    if constexpr (has_fold && What != Scatter::force) {
      if (extra_[p] != 0.0) {
        const std::size_t j = j0 + 1;
        if (!Weights && j < below) list.push_back({j, mp * extra_[p], 0.0, 0.0, Deferred::Kind::mass});
        else gm[2 * j] += mp * extra_[p];
      }
    }
  }
}

// G2P on lane t: the particles' velocities (FLIP, with a PIC fraction) and, with Positions,
// positions and extents; with remap the updated momenta go back to the grid with the same
// weights (lists as in scatter()). Pic: pic_ > 0 (FLIP otherwise, without the PIC velocity sum).
template <class Shape>
template <bool Positions, bool Pic, bool Single>
void Kernel<Shape>::grid_to_particles(int t, double dt, bool remap) {
  const auto [lo, hi] = chunk(t);
  Lane& L = team_.lane(t);
  L.list.clear();
  const std::size_t below = Single ? 0 : L.below;
  double* gp = G_.mp.data() + 1;  // node j's momentum at gp[2 j]
  const double* gv = G_.v.data();
  const double* gvL = G_.vL.data();
  // Lane 0 starts from the first particle's position of the start of the step, as one pass.
  double vmax = 0.0, xmin = t == 0 ? P_.x[0] : std::numeric_limits<double>::infinity(), xmax = 0.0;
  const double pic = pic_;
  for (std::size_t p = lo; p < hi; ++p) {
    const double* w = &w_[p * K];
    const int i0 = i0_[p];
    double dv = 0.0, vx = 0.0;
    for (int k = 0; k < K; ++k) {
      dv += w[k] * (gvL[i0 + k] - gv[i0 + k]);
      if constexpr (Positions || Pic) vx += w[k] * gvL[i0 + k];
    }
    double vp;
    if constexpr (Pic) vp = (1.0 - pic) * (P_.v[p] + dv) + pic * vx;
    else vp = P_.v[p] + dv;
    P_.v[p] = vp;
    if (remap) {
      const double mv = P_.m[p] * vp;
      const std::size_t j0 = static_cast<std::size_t>(i0);
      if (Single || j0 >= below) [[likely]] {
        for (int k = 0; k < K; ++k) gp[2 * (j0 + k)] += mv * w[k];
      } else {
        for (int k = 0; k < K; ++k) {
          if (j0 + k < below) L.list.push_back({j0 + k, 0.0, mv * w[k], 0.0, Deferred::Kind::momentum});
          else gp[2 * (j0 + k)] += mv * w[k];
        }
      }
    }
    vmax = std::max(vmax, std::abs(vp));
    if constexpr (Positions) {
      const double xp = P_.x[p] + dt * vx;
      P_.x[p] = xp;
      xmin = std::min(xmin, xp);
      xmax = std::max(xmax, xp + P_.l[p]);
    }
  }
  L.vmax = vmax;
  L.xmin = xmin;
  L.xmax = xmax;
}

// Strain rate sum_i g_ip v_i from the grid velocities gv, then the constitutive update, the
// artificial viscosity and the particle's volume and half-length, on lane t of T.
// With Corners (tracked domains, MUSL: gv is also the corners' velocity), each particle's
// corners move with gv in its block and the particle is re-derived from them after its update
// (move_corners() otherwise). Hg (with Corners): the hourglass corner shifts.
// The particles go in blocks of kBlock, taken by the lanes dearest first (team.hpp); the viscous
// work is summed per block (law.end_block() likewise for the law's sums, a batched law's solve at
// the end of its group and the cell mix), then over the blocks in order. Lane
// 0 then calls law.finish(dt) (the law's sums, the cell mix); `wait`: all lanes wait for it.
template <class Shape>
template <bool Corners, bool Hg, class Law>
void Kernel<Shape>::stress_pass(int t, int T, const double* gv, double dt, Law& law, bool wait) {
  const std::size_t n = P_.size();
  const std::size_t nb = (n + kBlock - 1) / kBlock;
  stress_prepare<Corners, Hg>(t, T, gv, dt, nb);
  Bounds bd;
  if constexpr (Corners) {
    if (t == 0) bd = {0.5 * (moved_corner<Hg>(0, gv, dt, cell_bound()) + corner_[1]), corner_[n]};
  }
  team_.guarded(t, [&] {
    if (T == 1) {
      for (std::size_t blk = lo_ / kBlock; blk < nb; ++blk) stress_block<Corners, Hg>(t, blk, gv, dt, law, bd);
      return;
    }
    for (;;) {
      const auto [b0, b1] = team_.next_unit(t);
      if (b0 >= b1 || team_.failed()) break;
      for (std::size_t blk = b0; blk < b1; ++blk) {
        const double c0 = ticks();
        stress_block<Corners, Hg>(t, blk, gv, dt, law, bd);
        // Smoothed: the split follows the fronts, not the noise of one step's timing.
        block_cost_[blk] = 0.5 * (block_cost_[blk] + (ticks() - c0));
      }
    }
  });
  team_.lane(t).xmin = bd.xmin;
  team_.lane(t).xmax = bd.xmax;
  sync(t, T);
  if (t == 0 && !team_.failed()) {
    for (std::size_t blk = 0; blk < nb; ++blk) visc_work_ += block_visc_[blk];
    // (The blocks below lo_ have never been in a pass: their rates are 0.)
    rate_max_ = 0.0;
    for (std::size_t blk = lo_ / kBlock; blk < nb; ++blk) rate_max_ = std::max(rate_max_, block_rate_[blk]);
    if constexpr (Corners) {
      corner_.swap(newc_);
      for (int l = 1; l < T; ++l) {
        bd.xmin = std::min(bd.xmin, team_.lane(l).xmin);
        bd.xmax = std::max(bd.xmax, team_.lane(l).xmax);
      }
      x_min_ = bd.xmin;
      x_max_ = bd.xmax;
    }
    // The law's sums and the cell mix (which writes the stresses the USF force reads next).
    team_.guarded(0, [&] {
      if constexpr (requires { law.finish(dt); }) law.finish(dt);
    });
  }
  if (wait) sync(t, T);
}

// Before the stress pass's blocks: c_E's extrema, the hourglass shifts, the block split, and
// with Corners newc_ sized for the moved corners.
template <class Shape>
template <bool Corners, bool Hg>
void Kernel<Shape>::stress_prepare(int t, int T, const double* gv, double /*dt*/, std::size_t nb) {
  const std::size_t n = P_.size(), nn = G_.size();
  if (t == 0) {
    if (cE_ > 0.0) extremum_.resize(nn);
    // (A copy at first: the corners below lo_ never move, in either buffer.)
    if constexpr (Corners)
      if (newc_.size() != n + 1) newc_ = corner_;
    block_visc_.resize(nb);
    block_rate_.resize(nb, 0.0);
    if (block_cost_.size() != nb) block_cost_.assign(nb, 1.0);
    team_.plan_units(T, block_cost_, block_group_, lo_ / kBlock);
    if constexpr (Corners && Hg) shift_.resize(n + 1);
  }
  // The lanes' largest stress (the shifts' tolerance) and velocity jump (the extrema's), one
  // barrier, then the shifts and the extrema.
  if constexpr (Corners && Hg) stress_max(t);
  if (cE_ > 0.0) jump_max(t, T, gv, nn);
  if ((Corners && Hg) || cE_ > 0.0) sync(t, T);
  if constexpr (Corners && Hg) corner_shifts(t, T);
  if (cE_ > 0.0) mark_extrema(t, T, gv, nn);
  sync(t, T);
}

// Corner c moved with gv (and its hourglass shift), from its position of the start of the step
// (corner_ is read only until the end of the pass).
template <class Shape>
template <bool Hg>
double Kernel<Shape>::moved_corner(std::size_t c, const double* gv, double dt, double last) const noexcept {
  double b = move_corner(corner_[c], gv, dt, last);
  if constexpr (Hg)
    if (c > 0) b += shift_[c];
  return b;
}

// One block of the stress pass on lane t (bd: the lane's bounds so far).
template <class Shape>
template <bool Corners, bool Hg, class Law>
void Kernel<Shape>::stress_block(int t, std::size_t blk, const double* gv, double dt, Law& law, Bounds& bd) {
  constexpr bool hg = Corners && Hg;
  const unsigned char* ext = extremum_.data();
  const double* shift = shift_.data();
  // q V_p = m_p h (c C + c_Q h |d|) d: no division by the volume.
  const double hC = G_.h * C_, hhQ = G_.h * G_.h * cQ_;
  const std::size_t lo = blk * kBlock, hi = std::min(P_.size(), lo + kBlock);
  double visc = 0.0, rmax = 0.0;
  // The moved left corner of the block's first particle (the previous block, maybe another
  // lane's, stores it; here it is only recomputed), then each particle's right corner.
  double c_left = 0.0;
  const double last = cell_bound();
  if constexpr (Corners) {
    c_left = moved_corner<Hg>(lo, gv, dt, last);
    if (lo == 0) newc_[0] = c_left;
  }
  for (std::size_t p = lo; p < hi; ++p) {
    if constexpr (Corners && !Hg && requires { Law::linear_elastic; }) {
      if (p + 1 < hi && hooke_pair(p, gv, dt, law.E, last, hC, hhQ, c_left, visc, rmax, bd)) {
        ++p;
        continue;
      }
    }
    const double* g = &g_[p * K];
    const int i0 = i0_[p];
    double d = 0.0;  // dv/dx
    for (int k = 0; k < K; ++k) d += g[k] * gv[i0 + k];
    double dd = d, dh = 0.0, s0 = 0.0;  // dv/dx of the domain, with the hourglass corner shifts
    if constexpr (hg) {
      dh = (shift[p + 1] - shift[p]) / (2.0 * P_.l[p] * dt);
      dd = d + dh;
      s0 = P_.sigma[p];
    }
    const double e = ref_strain_ ? dd * (P_.V[p] * inv_V0_[p]) : dd;  // measure handed on
    rate_[p] = e;
    rmax = std::max(rmax, std::abs(e));
    // c_X: on a particle of martensite at rest (after its last step: read before this step's
    // update, so that a batched law, which updates at the end of its group, gives the same).
    double resting = 0.0;
    if constexpr (requires { law.martensite_at_rest(p); }) resting = cX_ > 0.0 ? law.martensite_at_rest(p) : 0.0;
    law(p, e, dt, t);
    // The stress power the shifts take (trapezoidal in the stress; a batched law updates the
    // stress at the end of its group: the start stress then).
    if constexpr (hg) visc -= 0.5 * (s0 + P_.sigma[p]) * P_.V[p] * dh * dt;
    P_.eps[p] += e * dt;
    if (visc_) {
      // q = rho h (c_L C + c_Q h |d|) d: resists extension and compression alike (the fronts
      // of this rod are tension fronts), power q d V.
      const double cl = linear_viscosity(ext, i0, resting);
      const double qV = P_.m[p] * (cl * hC + hhQ * std::abs(d)) * d;
      P_.q[p] = qV;
      visc += qV * d * dt;
    }
    if constexpr (Corners) {
      const double a = c_left, b = moved_corner<Hg>(p + 1, gv, dt, last);
      newc_[p + 1] = b;
      c_left = b;
      from_corners(p, a, b);
      bd.xmin = std::min(bd.xmin, P_.x[p]);
      bd.xmax = std::max(bd.xmax, b);
    } else if constexpr (!Shape::domains) {
      const double s = 1.0 + d * dt;
      P_.V[p] *= s;
      P_.l[p] *= s;
    }
  }
  block_visc_[blk] = visc;
  block_rate_[blk] = rmax;
  if constexpr (requires { law.end_block(t, blk, dt); }) law.end_block(t, blk, dt);
}

// stress_block()'s body for Hooke's law, tracked domains, no hourglass shifts, on particles p and
// p + 1 in the two lanes of SSE2 registers (x86-64's baseline): the same operations in the same
// order per particle (no fused multiply-add), the sums in particle order, so the same values
// bit for bit. (The scalar body is ~110 instructions per particle, a third of the elastic rod's
// step; docs/perf/mpm.md session 10.)
template <class Shape>
inline bool Kernel<Shape>::hooke_pair(std::size_t p, const double* gv, double dt, double E, double last, double hC,
                               double hhQ, double& c_left, double& visc, double& rmax, Bounds& bd) noexcept {
#if defined(__SSE2__)
  // The right corners p + 1 and p + 2 first: outside the grid, the scalar body (which holds it).
  const __m128d c = _mm_loadu_pd(&corner_[p + 1]);
  const __m128d s = _mm_mul_pd(c, _mm_set1_pd(G_.inv_h));
  const __m128d in = _mm_and_pd(_mm_cmpge_pd(s, _mm_setzero_pd()), _mm_cmplt_pd(s, _mm_set1_pd(last)));
  if (_mm_movemask_pd(in) != 3) return false;
  auto pair = [](const double* a, const double* b) { return _mm_loadh_pd(_mm_load_sd(a), b); };
  const __m128d sign = _mm_set1_pd(-0.0), dtv = _mm_set1_pd(dt);
  const int ia = i0_[p], ib = i0_[p + 1];
  const double* g = &g_[p * K];
  __m128d d = _mm_setzero_pd();  // dv/dx: ((0 + g0 v0) + g1 v1) + g2 v2, as the scalar loop
  for (int k = 0; k < K; ++k) d = _mm_add_pd(d, _mm_mul_pd(pair(g + k, g + K + k), pair(gv + ia + k, gv + ib + k)));
  const __m128d e = ref_strain_ ? _mm_mul_pd(d, _mm_mul_pd(_mm_loadu_pd(&P_.V[p]), _mm_loadu_pd(&inv_V0_[p]))) : d;
  _mm_storeu_pd(&rate_[p], e);
  const __m128d ae = _mm_andnot_pd(sign, e);
  rmax = std::max(rmax, std::max(_mm_cvtsd_f64(ae), _mm_cvtsd_f64(_mm_unpackhi_pd(ae, ae))));
  // The law: sigma += (E e) dt; the strain: eps += e dt.
  _mm_storeu_pd(&P_.sigma[p], _mm_add_pd(_mm_loadu_pd(&P_.sigma[p]), _mm_mul_pd(_mm_mul_pd(_mm_set1_pd(E), e), dtv)));
  _mm_storeu_pd(&P_.eps[p], _mm_add_pd(_mm_loadu_pd(&P_.eps[p]), _mm_mul_pd(e, dtv)));
  if (visc_) {
    // (No martensite under Hooke's law: c_X's weight is 0. The register from the two values: a
    // 16-byte load of two 8-byte stores would stall.)
    const unsigned char* ext = extremum_.data();
    const __m128d cl = _mm_set_pd(linear_viscosity(ext, ib, 0.0), linear_viscosity(ext, ia, 0.0));
    const __m128d ad = _mm_andnot_pd(sign, d);
    const __m128d qV = _mm_mul_pd(
        _mm_mul_pd(_mm_loadu_pd(&P_.m[p]), _mm_add_pd(_mm_mul_pd(cl, _mm_set1_pd(hC)), _mm_mul_pd(_mm_set1_pd(hhQ), ad))), d);
    _mm_storeu_pd(&P_.q[p], qV);
    const __m128d w = _mm_mul_pd(_mm_mul_pd(qV, d), dtv);
    visc += _mm_cvtsd_f64(w);
    visc += _mm_cvtsd_f64(_mm_unpackhi_pd(w, w));
  }
  // The corners moved: c + dt ((1 - f) v_i + f v_{i+1}), then the two domains from them.
  const __m128i i = _mm_cvttpd_epi32(s);
  const __m128d f = _mm_sub_pd(s, _mm_cvtepi32_pd(i));
  const int j0 = _mm_cvtsi128_si32(i), j1 = _mm_cvtsi128_si32(_mm_shuffle_epi32(i, 1));
  const __m128d vi = pair(gv + j0, gv + j1), vi1 = pair(gv + j0 + 1, gv + j1 + 1);
  const __m128d b = _mm_add_pd(c, _mm_mul_pd(dtv, _mm_add_pd(_mm_mul_pd(_mm_sub_pd(_mm_set1_pd(1.0), f), vi), _mm_mul_pd(f, vi1))));
  _mm_storeu_pd(&newc_[p + 1], b);
  const __m128d a = _mm_unpacklo_pd(_mm_set_sd(c_left), b);  // (c_left, b_p)
  const __m128d x = _mm_mul_pd(_mm_set1_pd(0.5), _mm_add_pd(a, b)), len = _mm_sub_pd(b, a);
  _mm_storeu_pd(&P_.x[p], x);
  _mm_storeu_pd(&P_.l[p], _mm_mul_pd(_mm_set1_pd(0.5), len));
  _mm_storeu_pd(&P_.V[p], _mm_mul_pd(_mm_set1_pd(area_), len));
  c_left = _mm_cvtsd_f64(_mm_unpackhi_pd(b, b));
  // (From the registers: a load of half a 16-byte store just made would wait for it.)
  bd.xmin = std::min(bd.xmin, _mm_cvtsd_f64(x));
  bd.xmin = std::min(bd.xmin, _mm_cvtsd_f64(_mm_unpackhi_pd(x, x)));
  bd.xmax = std::max(bd.xmax, _mm_cvtsd_f64(b));
  bd.xmax = std::max(bd.xmax, c_left);
  return true;
#else
  (void)p, (void)gv, (void)dt, (void)E, (void)last, (void)hC, (void)hhQ, (void)c_left, (void)visc, (void)rmax, (void)bd;
  return false;
#endif
}

// c_E marks the local extrema of the grid velocity gv over the nn nodes, above round-off of the
// largest velocity jump. Part 1 on lane t of T: the largest jump of the lane's nodes.
template <class Shape>
void Kernel<Shape>::jump_max(int t, int T, const double* gv, std::size_t nn) {
  const auto [a, b] = nodes(t, T, nn);
  double dmax = 0.0;
  std::size_t i = std::max<std::size_t>(a, 1);
  // Two nodes at a time in SSE2 registers, the same values (a maximum is exact in any order;
  // minpd / maxpd are std::min / std::max with the arguments so ordered).
#if defined(__SSE2__)
  const __m128d sign = _mm_set1_pd(-0.0);
  __m128d m2 = _mm_setzero_pd();
  for (; i + 1 < b; i += 2)
    m2 = _mm_max_pd(_mm_andnot_pd(sign, _mm_sub_pd(_mm_loadu_pd(gv + i), _mm_loadu_pd(gv + i - 1))), m2);
  dmax = std::max(_mm_cvtsd_f64(m2), _mm_cvtsd_f64(_mm_unpackhi_pd(m2, m2)));
#endif
  for (; i < b; ++i) dmax = std::max(dmax, std::abs(gv[i] - gv[i - 1]));
  team_.lane(t).dmax = dmax;
}

// Part 2, after every lane's part 1: the extrema of the lane's nodes (lane 0 has sized
// extremum_ before the barrier between).
template <class Shape>
void Kernel<Shape>::mark_extrema(int t, int T, const double* gv, std::size_t nn) {
  const auto [a, b] = nodes(t, T, nn);
  double dmax = 0.0;
  for (int l = 0; l < T; ++l) dmax = std::max(dmax, team_.lane(l).dmax);
  const double tol = 1e-3 * dmax;
  const std::size_t end = std::min(b, nn - 1);
  std::size_t i = std::max<std::size_t>(a, 1);
#if defined(__SSE2__)
  const __m128d sign = _mm_set1_pd(-0.0);
  const __m128d tv = _mm_set1_pd(tol), zero = _mm_setzero_pd();
  for (; i + 1 < end; i += 2) {
    const __m128d v0 = _mm_loadu_pd(gv + i);
    const __m128d u = _mm_sub_pd(v0, _mm_loadu_pd(gv + i - 1)), v = _mm_sub_pd(_mm_loadu_pd(gv + i + 1), v0);
    const __m128d lo = _mm_min_pd(_mm_andnot_pd(sign, v), _mm_andnot_pd(sign, u));  // std::min(|u|, |v|)
    const int m = _mm_movemask_pd(_mm_and_pd(_mm_cmplt_pd(_mm_mul_pd(u, v), zero), _mm_cmpgt_pd(lo, tv)));
    extremum_[i] = static_cast<unsigned char>(m & 1);
    extremum_[i + 1] = static_cast<unsigned char>(m >> 1);
  }
#endif
  for (; i < end; ++i) {
    const double u = gv[i] - gv[i - 1], v = gv[i + 1] - gv[i];
    extremum_[i] = (u * v < 0.0) & (std::min(std::abs(u), std::abs(v)) > tol);
  }
  if (t == 0) {
    extremum_[0] = 0;
    extremum_[nn - 1] = 0;
  }
}

// The hourglass shifts on lane t of T: the largest stress of the lane's particles (stress_max()),
// then, after every lane's and a barrier, the shifts of the lane's corners (corner_shifts(); lane 0
// has sized shift_ before the barrier).
template <class Shape>
void Kernel<Shape>::stress_max(int t) {
  // (Below lo_ every stress is 0 and every shift stays 0.)
  const auto [c_lo, c_hi] = chunk(t);
  const double* s = P_.sigma.data();
  double smax = 0.0;
  for (std::size_t p = c_lo; p < c_hi; ++p) smax = std::max(smax, std::abs(s[p]));
  team_.lane(t).smax = smax;
}

template <class Shape>
void Kernel<Shape>::corner_shifts(int t, int T) {
  const std::size_t n = P_.size();
  const auto [c_lo, c_hi] = chunk(t);
  const double* s = P_.sigma.data();
  const double E = P_.m[0] * inv_V0_[0] * C_ * C_;
  double smax = 0.0;
  for (int l = 0; l < T; ++l) smax = std::max(smax, team_.lane(l).smax);
  const double tol = kHourglassTolerance * smax;
  for (std::size_t c = c_lo; c < c_hi; ++c) {
    shift_[c] = 0.0;
    if (c == 0) continue;
    double jump = s[c] - s[c - 1];
    if (c >= 2 && c + 1 < n) {
      // Only a zigzag or a spike is the mode, continuously: its depth z (the jump, at most the
      // larger neighbouring jump of the opposite sign; 0 unless one has it) limits the corrected
      // jump J to kZigzagLimit z, less the tolerance (a gate made the rod's result jump with a
      // point tolerance's change, docs/mpm.md). The larger, not the smaller (session 9): a single
      // particle beyond both neighbours, at the top of a rate-dependent shock, has a small jump
      // on its far side and none of the opposite sign on its near side, and the smaller left it
      // alone (docs/mpm.md, "Quadratic viscosity" and "Cell-state mixing").
      const double dl = s[c - 1] - s[c - 2], dr = s[c + 1] - s[c];
      const double sg = jump < 0.0 ? -1.0 : 1.0;
      const double z = std::min(std::abs(jump), std::max({0.0, -sg * dl, -sg * dr}));
      const double J = jump - (s[c + 1] - s[c - 2]) / 3.0;
      const double a = std::max(0.0, std::min(std::abs(J), kZigzagLimit * z) - tol);
      if (!(a > 0.0)) continue;
      jump = sg * a;
    }
    const double k = E / (2.0 * P_.l[c - 1]) + E / (2.0 * P_.l[c]);
    shift_[c] = hg_ * jump / k;
  }
}

template <class Shape>
void Kernel<Shape>::move_corners(const double* gv, double dt) {
  const std::size_t n = P_.size();
  const double last = cell_bound();
  for (std::size_t c = lo_; c <= n; ++c) corner_[c] = move_corner(corner_[c], gv, dt, last);
  double xmin = 0.5 * (corner_[0] + corner_[1]), xmax = corner_[n];
  for (std::size_t p = lo_; p < n; ++p) {
    from_corners(p, corner_[p], corner_[p + 1]);
    xmin = std::min(xmin, P_.x[p]);
    xmax = std::max(xmax, corner_[p + 1]);
  }
  x_min_ = xmin;
  x_max_ = xmax;
}

template <class Shape>
void Kernel<Shape>::add_traction(double F) {
  ext_lo_ = ext_hi_ = 0;
  if (F == 0.0) return;
  if (traction_ == TractionMode::boundary_node) {
    ext_lo_ = end_node();
    ext_hi_ = ext_lo_ + 1;
    ext_[0] = F;
    G_.f[ext_lo_] += F;
    return;
  }
  if constexpr (has_surface)
  if (traction_ == TractionMode::surface) {
    // A surface force at the current end of the rod, mapped with the shape's surface weights:
    // consistent with the internal force, so a uniform stress equal to the traction is in
    // equilibrium up to the last particle (no boundary layer).
    double w[K];
    const int i0 = Shape::surface(end_position(), G_.inv_h, w);
    ext_lo_ = static_cast<std::size_t>(i0);
    ext_hi_ = ext_lo_ + K;
    for (int k = 0; k < K; ++k) {
      ext_[static_cast<std::size_t>(k)] = F * w[k];
      G_.f[ext_lo_ + static_cast<std::size_t>(k)] += F * w[k];
    }
    return;
  }
  // Eq. (48): the load shared by the particles of the last h cell layers (by mass), mapped
  // with their shape functions.
  const std::size_t n = P_.size();
  int lo = i0_[layer_first_], hi = lo;
  for (std::size_t p = layer_first_; p < n; ++p) {
    lo = std::min(lo, i0_[p]);
    hi = std::max(hi, i0_[p]);
  }
  ext_lo_ = static_cast<std::size_t>(lo);
  ext_hi_ = static_cast<std::size_t>(hi) + K;
  if (ext_hi_ - ext_lo_ > ext_.size()) ext_.resize(ext_hi_ - ext_lo_);
  std::fill_n(ext_.begin(), ext_hi_ - ext_lo_, 0.0);
  for (std::size_t p = layer_first_; p < n; ++p) {
    const double fp = F * layer_share_[p];
    const double* w = &w_[p * K];
    const std::size_t i0 = static_cast<std::size_t>(i0_[p]);
    for (int k = 0; k < K; ++k) ext_[i0 + k - ext_lo_] += fp * w[k];
  }
  for (std::size_t i = ext_lo_; i < ext_hi_; ++i) G_.f[i] += ext_[i - ext_lo_];
}

template <class Shape>
void Kernel<Shape>::set_window() {
  const std::size_t n = P_.size();
  const std::size_t unit = kBlock * std::max<std::size_t>(1, block_group_);
  std::size_t lo = rest_end_ > kRestMargin ? rest_end_ - kRestMargin : 0;
  if (!layer_share_.empty()) lo = std::min(lo, layer_first_);
  lo = std::min(lo / unit * unit, n);
  // Particles that join: their centres and extents re-derived from their (unmoved) corners, as
  // every stress pass before would have (the same value each time).
  if constexpr (Shape::domains)
    for (std::size_t q = lo; q < lo_; ++q) from_corners(q, corner_[q], corner_[q + 1]);
  lo_ = lo;
  node_lo_ = 0;
  if (lo_ > 0) {
    const double e = (P_.x[lo_] - P_.l[lo_]) * G_.inv_h;
    node_lo_ = e > 2.0 ? static_cast<std::size_t>(e) - 2 : 0;
  }
}

}  // namespace smawave::mpm
