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
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "shape.hpp"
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
  std::vector<double> m, p, f, v, vL;
  std::size_t size() const noexcept { return m.size(); }
  void resize(std::size_t n) {
    m.resize(n, 0.0);
    p.resize(n, 0.0);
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

  // Nodes [0, active) can carry mass this step.
  std::size_t active_nodes() const noexcept {
    return static_cast<std::size_t>(std::max(x_max_, end_position()) * G_.inv_h) + 4;
  }

  // One step from t to t + dt. law(p, eps_dot, dt) updates P.sigma[p] (and any constitutive state) given the
  // strain rate in the chosen measure.
  template <class Law>
  StepReport step(double t, double dt, const EndLoad& load, Law&& law) {
    require_in_range(t);
    const std::size_t nn = active_nodes();
    if (nn + 2 > G_.size()) G_.resize(nn + nn / 8 + 8);
    std::fill_n(G_.m.begin(), nn, 0.0);
    std::fill_n(G_.p.begin(), nn, 0.0);
    std::fill_n(G_.f.begin(), nn, 0.0);
    const bool usf = order_ == Update::usf;
    if (usf)
      particles_to_grid<true>(nn, load);
    else
      particles_to_grid<false>(nn, load);
    if (usf) {
      update_stress<false, false>(G_.v.data(), dt, law);
      add_internal_force();
    }
    StepReport rep;
    grid_update(nn, dt, load, rep);
    // G2P: FLIP velocity, positions with the grid velocity; for MUSL the updated momenta are
    // re-mapped with the same weights in the same pass.
    const bool musl = order_ == Update::musl;
    // The updated momenta are re-mapped for MUSL's strain rate and, with tracked domains, for
    // the corner velocities of every update order.
    const bool remap = musl || Shape::domains;
    // With tracked domains the corners re-derive every centre and the extents after G2P, so
    // G2P's positions are dead, except with a velocity end, whose constraint of the re-mapped
    // velocities reads the end position and the extent in between.
    const bool positions = !Shape::domains || load.velocity;
    if (pic_ > 0.0) {
      if (positions) grid_to_particles<true, true>(nn, dt, remap, rep);
      else grid_to_particles<false, true>(nn, dt, remap, rep);
    } else {
      if (positions) grid_to_particles<true, false>(nn, dt, remap, rep);
      else grid_to_particles<false, false>(nn, dt, remap, rep);
    }
    double* gv = G_.v.data();
    if (remap) {
      const double* gm = G_.m.data();
      const double* gp = G_.p.data();
      const double m_tiny = 1e-12 * P_.m[0];
      for (std::size_t i = 0; i < nn; ++i) gv[i] = gm[i] > m_tiny ? gp[i] / gm[i] : 0.0;
      gv[0] = 0.0;
      if (load.velocity) constrain_end(gv, load.v_end, nullptr);
    }
    // The domain corners move with the re-mapped velocities (for MUSL those of the strain rate),
    // not with v^L: at a node that the end of the rod has only just reached (mass ~ its overlap
    // squared, force ~ its overlap) v^L is large, and the end corner would take its share of it.
    // For MUSL the corners move in the stress pass (the same velocities, one pass fewer).
    if (order_ == Update::usl) {
      update_stress<false, false>(G_.vL.data(), dt, law);
    } else if (musl) {
      // Hourglass control needs the tracked domains (checked at load).
      if (Shape::domains && hg_ > 0.0)
        update_stress<Shape::domains, Shape::domains>(gv, dt, law);
      else
        update_stress<Shape::domains, false>(gv, dt, law);
    }
    if constexpr (Shape::domains)
      if (!musl) move_corners(gv, dt);
    return rep;
  }

  // Artificial viscosity (von Neumann-Richtmyer with a linear term) with coefficients c_L, c_Q
  // and the bar speed C (m/s) of the stiffest phase. Off when both are 0.
  // c_E adds a linear term only for particles whose nodes include a local extremum of the grid
  // velocity (a new extremum is ringing: a monotone front has none), so that the ringing behind
  // a shock is damped without smearing the fronts.
  void set_viscosity(double cL, double cQ, double C, double cE = 0.0) noexcept {
    cL_ = cL;
    cQ_ = cQ;
    cE_ = cE;
    C_ = C;
    visc_ = cL > 0.0 || cQ > 0.0 || cE > 0.0;
  }
  // J, work done against the artificial viscosity so far (dissipated by it).
  double viscous_work() const noexcept { return visc_work_; }

  // Particle velocity update v_p <- (1 - a) (v_p + sum w dv) + a sum w v^L: a = 0 is FLIP
  // (eq. 57), a = 1 is PIC (strongly dissipative); a small a damps particle-level noise.
  void set_pic_fraction(double a) noexcept { pic_ = a; }

  // Hourglass control of the tracked domains (MUSL): see corner_shifts(). 0 = off.
  void set_hourglass(double hg) noexcept { hg_ = hg; }

  // Strain rate (chosen measure) of the last step, per particle.
  const std::vector<double>& rates() const noexcept { return rate_; }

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

  // P2G: weights at the positions of the start of the step; mass, momentum (and, except
  // for USF, the internal force with the stress of the start of the step); the grid velocity.
  template <bool Usf>
  void particles_to_grid(std::size_t nn, const EndLoad& load) {
    const std::size_t n = P_.size();
    double* gm = G_.m.data();
    double* gp = G_.p.data();
    double* gf = G_.f.data();
    for (std::size_t p = 0; p < n; ++p) {
      double* w = &w_[p * K];
      double* g = &g_[p * K];
      int i0 = Shape::eval(P_.x[p], P_.l[p], G_.inv_h, w, g);
      double mass_extra = 0.0;
      if constexpr (requires { Shape::fold_wall(w, g, &mass_extra); }) {
        if (i0 < 0) [[unlikely]]
          i0 = Shape::fold_wall(w, g, &mass_extra);
      }
      i0_[p] = i0;
      const double mp = P_.m[p], mv = mp * P_.v[p], vs = -(P_.V[p] * P_.sigma[p] + P_.q[p]);
      for (int k = 0; k < K; ++k) {
        gm[i0 + k] += mp * w[k];
        gp[i0 + k] += mv * w[k];
        if constexpr (!Usf) gf[i0 + k] += vs * g[k];
      }
      if (mass_extra != 0.0) gm[i0 + 1] += mp * mass_extra;
    }
    const double m_tiny = 1e-12 * P_.m[0];
    for (std::size_t i = 0; i < nn; ++i) G_.v[i] = gm[i] > m_tiny ? gp[i] / gm[i] : 0.0;
    G_.v[0] = 0.0;
    if (load.velocity) constrain_end(G_.v.data(), load.v_start, nullptr);
  }

  // USF: the internal force with the stress just updated.
  void add_internal_force() {
    const std::size_t n = P_.size();
    double* gf = G_.f.data();
    for (std::size_t p = 0; p < n; ++p) {
      const double vs = -(P_.V[p] * P_.sigma[p] + P_.q[p]);
      const double* g = &g_[p * K];
      const int i0 = i0_[p];
      for (int k = 0; k < K; ++k) gf[i0 + k] += vs * g[k];
    }
  }

  // The external force of a traction end, the updated grid velocity v^L and the work of the end.
  void grid_update(std::size_t nn, double dt, const EndLoad& load, StepReport& rep) {
    ext_lo_ = ext_hi_ = 0;
    if (!load.velocity) add_traction(load.force);
    const double* gm = G_.m.data();
    const double* gf = G_.f.data();
    double* gv = G_.v.data();
    double* gvL = G_.vL.data();
    const double m_tiny = 1e-12 * P_.m[0];
    for (std::size_t i = 0; i < nn; ++i)
      gvL[i] = gm[i] > m_tiny ? gv[i] + dt * gf[i] / gm[i] : 0.0;
    gvL[0] = 0.0;
    if (load.velocity) {
      constrain_end(gvL, load.v_end, &rep.work);
    } else {
      for (std::size_t i = ext_lo_; i < ext_hi_; ++i)
        rep.work += dt * ext_[i - ext_lo_] * 0.5 * (gv[i] + gvL[i]);
    }
  }

  // G2P: the particles' velocities (FLIP, with a PIC fraction) and, with Positions, positions
  // and extents; with remap the updated momenta go back to the grid with the same weights.
  // Pic: pic_ > 0 (FLIP otherwise, without the PIC velocity sum).
  template <bool Positions, bool Pic>
  void grid_to_particles(std::size_t nn, double dt, bool remap, StepReport& rep) {
    const std::size_t n = P_.size();
    double* gp = G_.p.data();
    const double* gv = G_.v.data();
    const double* gvL = G_.vL.data();
    if (remap) std::fill_n(gp, nn, 0.0);
    double vmax = 0.0, xmin = P_.x[0], xmax = 0.0;
    const double pic = pic_;
    for (std::size_t p = 0; p < n; ++p) {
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
        for (int k = 0; k < K; ++k) gp[i0 + k] += mv * w[k];
      }
      vmax = std::max(vmax, std::abs(vp));
      if constexpr (Positions) {
        const double xp = P_.x[p] + dt * vx;
        P_.x[p] = xp;
        xmin = std::min(xmin, xp);
        xmax = std::max(xmax, xp + P_.l[p]);
      }
    }
    rep.v_max = vmax;
    if constexpr (Positions) {
      x_min_ = xmin;
      x_max_ = xmax;
    }
  }

  // Strain rate sum_i g_ip v_i from the grid velocities gv, then the constitutive update, the
  // artificial viscosity and the particle's volume and half-length.
  // With Corners (tracked domains, MUSL: gv is also the corners' velocity), each particle's
  // right corner moves in the same pass and the particle is re-derived from its corners after
  // its update (move_corners() otherwise). Hg (with Corners): the hourglass corner shifts.
  template <bool Corners, bool Hg, class Law>
  void update_stress(const double* gv, double dt, Law& law) {
    const std::size_t n = P_.size();
    const std::size_t nn = G_.size();
    if (cE_ > 0.0) mark_extrema(gv, nn);
    const unsigned char* ext = extremum_.data();
    // q V_p = m_p h (c C + c_Q h |d|) d: no division by the volume.
    const double hC = G_.h * C_, hhQ = G_.h * G_.h * cQ_;
    const std::size_t last = nn - 2;
    double c_next = 0.0, xmin = 0.0, xmax = 0.0;
    constexpr bool hg = Corners && Hg;
    if constexpr (hg) corner_shifts();
    const double* shift = shift_.data();
    if constexpr (Corners) {
      c_next = move_corner(corner_[0], gv, dt, last);
      corner_[0] = c_next;
      xmin = 0.5 * (corner_[0] + corner_[1]);
      xmax = corner_[n];
    }
    for (std::size_t p = 0; p < n; ++p) {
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
      law(p, e, dt);
      // The stress power the shifts take (trapezoidal in the stress; a batched law updates the
      // stress after the pass: the start stress then).
      if constexpr (hg) visc_work_ -= 0.5 * (s0 + P_.sigma[p]) * P_.V[p] * dh * dt;
      P_.eps[p] += e * dt;
      if (visc_) {
        // q = rho h (c_L C + c_Q h |d|) d: resists extension and compression alike (the fronts
        // of this rod are tension fronts), power q d V.
        double cl = cL_;
        if (cE_ > 0.0) {
          unsigned char any = 0;
          for (int k = 0; k < K; ++k) any |= ext[static_cast<std::size_t>(i0 + k)];
          cl += any ? cE_ : 0.0;
        }
        const double qV = P_.m[p] * (cl * hC + hhQ * std::abs(d)) * d;
        P_.q[p] = qV;
        visc_work_ += qV * d * dt;
      }
      if constexpr (Corners) {
        const double a = c_next;
        double b = move_corner(corner_[p + 1], gv, dt, last);
        if constexpr (hg) b += shift[p + 1];
        corner_[p + 1] = b;
        c_next = b;
        const double xp = 0.5 * (a + b);
        P_.x[p] = xp;
        P_.l[p] = 0.5 * (b - a);
        P_.V[p] = area_ * (b - a);
        xmin = std::min(xmin, xp);
        xmax = std::max(xmax, b);
      } else if constexpr (!Shape::domains) {
        const double s = 1.0 + d * dt;
        P_.V[p] *= s;
        P_.l[p] *= s;
      }
    }
    if constexpr (Corners) {
      x_min_ = xmin;
      x_max_ = xmax;
    }
    if constexpr (requires { law.finish(dt); }) law.finish(dt);  // a batched law's solve
  }

  // c_E: the local extrema of the grid velocity gv, above round-off of the largest velocity jump.
  void mark_extrema(const double* gv, std::size_t nn) {
    extremum_.resize(nn);
    double dmax = 0.0;
    for (std::size_t i = 1; i < nn; ++i) dmax = std::max(dmax, std::abs(gv[i] - gv[i - 1]));
    const double tol = 1e-3 * dmax;
    extremum_[0] = 0;
    extremum_[nn - 1] = 0;
    for (std::size_t i = 1; i + 1 < nn; ++i) {
      const double a = gv[i] - gv[i - 1], b = gv[i + 1] - gv[i];
      extremum_[i] = (a * b < 0.0) & (std::min(std::abs(a), std::abs(b)) > tol);
    }
  }

  // Hourglass control of the tracked domains. A stress difference between two neighbouring
  // particles whose shared corner lies inside a cell is invisible to the grid (both have the same
  // weight gradients there), so nothing evens it out: behind a composite shock the two particles
  // of a cell keep different strains (the odd-even mode, docs/mpm.md). Each inner corner c (between
  // particles c - 1 and c) is shifted by hg times the displacement that would even out their
  // stresses with the stiffest modulus E = rho C^2, using the stress jump minus the local mean
  // gradient (s_{c+1} - s_{c-2}) / 3, so that a linear stress field is left alone; the two corners
  // next to the ends use the plain jump. The shifts enter the strain rates handed to the points
  // (the domains and the strains stay consistent) and the stress power they take is counted as
  // dissipated with the viscosity's. The odd-even mode decays by 1 - (8/3) hg E_t / E per step.
  void corner_shifts() {
    const std::size_t n = P_.size();
    shift_.assign(n + 1, 0.0);
    const double* s = P_.sigma.data();
    const double E = P_.m[0] * inv_V0_[0] * C_ * C_;
    for (std::size_t c = 1; c < n; ++c) {
      double jump = s[c] - s[c - 1];
      if (c >= 2 && c + 1 < n) jump -= (s[c + 1] - s[c - 2]) / 3.0;
      const double k = E / (2.0 * P_.l[c - 1]) + E / (2.0 * P_.l[c]);
      shift_[c] = hg_ * jump / k;
    }
  }

  // A corner c moved with the hat-interpolated grid velocity gv; a corner outside the grid (an
  // unstable run, caught at the next step) holds still.
  [[gnu::always_inline]] double move_corner(double c, const double* gv, double dt,
                                            std::size_t last) const noexcept {
    const double s = c * G_.inv_h;
    if (!(s >= 0.0 && s < static_cast<double>(last))) [[unlikely]]
      return c;
    const std::size_t i = static_cast<std::size_t>(s);
    const double f = s - static_cast<double>(i);
    return c + dt * ((1.0 - f) * gv[i] + f * gv[i + 1]);
  }

  // Contiguous particle domains: each corner moves with the grid velocity gv interpolated by the
  // hats at the corner, and every particle is re-derived from its two corners (centre, half-length,
  // volume). Moving centres and half-lengths separately (x_p with the particle's GIMP-averaged
  // velocity, l_p with its strain rate) lets gaps and overlaps open between neighbouring domains;
  // nothing restores them and on Fig. 10 at 4000 cells they grew from 1e-3 h to detachment of the
  // loaded end within 0.15 ms (docs/mpm.md).
  void move_corners(const double* gv, double dt) {
    const std::size_t n = P_.size();
    const std::size_t last = G_.size() - 2;
    for (double& c : corner_) c = move_corner(c, gv, dt, last);
    double xmin = 0.5 * (corner_[0] + corner_[1]), xmax = corner_[n];
    for (std::size_t p = 0; p < n; ++p) {
      const double a = corner_[p], b = corner_[p + 1];
      P_.x[p] = 0.5 * (a + b);
      P_.l[p] = 0.5 * (b - a);
      P_.V[p] = area_ * (b - a);
      xmin = std::min(xmin, P_.x[p]);
      xmax = std::max(xmax, b);
    }
    x_min_ = xmin;
    x_max_ = xmax;
  }

  void add_traction(double F) {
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

  // Velocity end: the end node and every node beyond it move with the prescribed velocity
  // (a rigid platen). With `work`, accumulates the reaction's work sum_i (m_i dv_i) v_mid,i (J;
  // the reaction force on node i is m_i dv_i / dt).
  void constrain_end(double* gv, double target, double* work) {
    const std::size_t nn = active_nodes();
    for (std::size_t i = end_node(); i < nn; ++i) {
      const double dv = target - gv[i];
      if (work) *work += G_.m[i] * dv * 0.5 * (G_.v[i] + target);
      gv[i] = target;
    }
  }

  Particles& P_;
  Grid& G_;
  bool visc_ = false;
  double cL_ = 0.0, cQ_ = 0.0, cE_ = 0.0, C_ = 0.0, visc_work_ = 0.0;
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
  std::vector<double> ext_ = std::vector<double>(8, 0.0);  // external nodal forces [lo, hi)
};

}  // namespace smawave::mpm
