#pragma once
// The grid loops of the MPM kernel (kernel.hpp) between P2G and the stress pass: the nodes'
// velocities, the ends' conditions, the updated velocity v^L and the work of the end, on the
// lanes of a step (team.hpp). Included by kernel.hpp only.
//
// Every node's values depend on that node alone, so one lane computes a node's velocity, its
// end conditions, its v^L and its cleared momentum in one loop, without a barrier between; the
// work of the end (a sum over nodes, in node order) is taken by lane 0 after G2P, from the same
// numbers. MUSL runs 11 barriers per step instead of 16, USF 15 instead of 18 (docs/perf/mpm.md,
// session 11); the results are the same bit for bit.

namespace smawave::mpm {

template <class Shape>
void Kernel<Shape>::fix_own(int t, int T, std::size_t a, std::size_t b, std::size_t e0, std::size_t na, double* v,
                            const EndLoad& load, double target) const noexcept {
  if (t == 0) v[0] = 0.0;
  if (!load.velocity) return;
  const std::size_t lo = t == 0 ? e0 : std::max(e0, a);
  const std::size_t hi = t + 1 == T ? na : std::min(na, b);
  for (std::size_t i = lo; i < hi; ++i) v[i] = target;
}

template <class Shape>
void Kernel<Shape>::grid_update(int t, int T, std::size_t nn, double dt, const EndLoad& load, bool usf, bool remap) {
  const auto [a, b] = nodes(t, T, nn);
  double* mp = G_.mp.data();
  const double* gf = G_.f.data();
  double* gv = G_.v.data();
  double* gvL = G_.vL.data();
  if (usf) {
    // USF: the velocities and their end conditions were set in P2G, before its stress pass; the
    // force of that pass, then the external force.
    if (t == 0) {
      apply_deferred(T);
      if (!load.velocity) add_traction(load.force);
    }
    sync(t, T);
  } else {
    node_velocities(a, b, gv);
    fix_own(t, T, a, b, vend_lo_, vend_hi_, gv, load, load.v_start);
  }
  // v^L_i = v_i + dt f_i / m_i, the ends, p_i = 0 for the re-map.
  const double tiny = m_tiny();
  for (std::size_t i = a; i < b; ++i) gvL[i] = node_vL(mp[2 * i], gv[i], gf[i], dt, tiny);
  fix_own(t, T, a, b, vend_lo_, vend_hi_, gvL, load, load.v_end);
  if (remap)
    for (std::size_t i = a; i < b; ++i) mp[2 * i + 1] = 0.0;
  sync(t, T);
}

// The work of the end in the step, after G2P: the grid's mass, force and v are those of the update
// still. A velocity end: the reaction's work sum_i (m_i dv_i) v_mid,i (J; the reaction force on
// node i is m_i dv_i / dt), dv_i from the end nodes' v^L before their constraint, recomputed by the
// same expression. A traction: sum_i dt F_i (v_i + v^L_i) / 2.
template <class Shape>
void Kernel<Shape>::end_work(double dt, const EndLoad& load, StepReport& rep) const noexcept {
  const double* gv = G_.v.data();
  const double* gvL = G_.vL.data();
  if (load.velocity) {
    const double* mp = G_.mp.data();
    const double* gf = G_.f.data();
    const double tiny = m_tiny();
    const double target = load.v_end;
    for (std::size_t i = vend_lo_; i < vend_hi_; ++i) {
      const double dv = target - node_vL(mp[2 * i], gv[i], gf[i], dt, tiny);
      rep.work += G_.m(i) * dv * 0.5 * (gv[i] + target);
    }
  } else {
    for (std::size_t i = ext_lo_; i < ext_hi_; ++i) rep.work += dt * ext_[i - ext_lo_] * 0.5 * (gv[i] + gvL[i]);
  }
}

template <class Shape>
void Kernel<Shape>::after_g2p(int t, int T, std::size_t nn, double dt, const EndLoad& load, bool positions, bool remap,
                              StepReport& rep) {
  double* gv = G_.v.data();
  if (t == 0) {
    end_work(dt, load, rep);
    double vmax = team_.lane(0).vmax, xmin = team_.lane(0).xmin, xmax = team_.lane(0).xmax;
    for (int l = 1; l < T; ++l) {
      const Lane& L = team_.lane(l);
      vmax = std::max(vmax, L.vmax);
      xmin = std::min(xmin, L.xmin);
      xmax = std::max(xmax, L.xmax);
    }
    rep.v_max = vmax;
    if (positions) {
      x_min_ = xmin;
      x_max_ = xmax;
    }
    if (remap) apply_deferred(T);
  }
  if (remap) {
    sync(t, T);
    // The end nodes from G2P's positions and extent.
    const std::size_t e0 = end_node(), na = active_nodes();
    const auto [a, b] = nodes(t, T, nn);
    node_velocities(a, b, gv);
    fix_own(t, T, a, b, e0, na, gv, load, load.v_end);
  }
  sync(t, T);
}

}  // namespace smawave::mpm
