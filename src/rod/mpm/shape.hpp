#pragma once
// Shape functions of the 1D MPM rod (internal to src/rod/mpm). Grid nodes at x_i = i h, i >= 0;
// node 0 is the fixed end. Each shape gives, for a particle at x with half-length l, the first
// node i0 and K weights w[k] = S_{i0+k}(x) and gradients g[k] = dS_{i0+k}/dx.
//
//  Linear:   the hat N_i(x) = max(0, 1 - |x - x_i| / h). Its gradient jumps when a particle
//            crosses a node: the cell-crossing noise of classic MPM.
//  Gimp:     contiguous-particle GIMP (Bardenhagen & Kober 2004): S_ip = (1/2l) int N_i over the
//            particle's domain [x - l, x + l], with l updated by the particle's stretch. Weights
//            and gradients are continuous in x: no cell-crossing noise. Needs l <= h/2.
//  BSpline2: the uniform quadratic B-spline (C1). At the fixed end the rod is mirrored (an odd
//            velocity image about x = 0, the image method of a rigid wall): the ghost node -1
//            is folded into node 1 with a minus sign for velocities and forces and a plus sign
//            for mass (see fold_wall()).
#include <cmath>

namespace smawave::mpm {

struct Linear {
  static constexpr int K = 2;
  static constexpr const char* name = "linear";
  static inline int eval(double x, double /*l*/, double inv_h, double* w, double* g) noexcept {
    const double s = x * inv_h;
    const int i0 = static_cast<int>(s);  // x >= 0
    const double f = s - i0;
    w[0] = 1.0 - f;
    w[1] = f;
    g[0] = -inv_h;
    g[1] = inv_h;
    return i0;
  }
};

struct Gimp {
  static constexpr int K = 3;
  static constexpr const char* name = "gimp";
  // One node at signed distance xi = x - x_i (in units of h), particle half-length lh (units
  // of h, lh <= 1/2).
  static inline void node(double xi, double lh, double inv_h, double& w, double& g) noexcept {
    const double a = std::abs(xi);
    const double sgn = xi < 0.0 ? -1.0 : 1.0;
    if (a >= 1.0 + lh) {
      w = 0.0;
      g = 0.0;
    } else if (a > 1.0 - lh) {
      const double d = 1.0 + lh - a;
      w = d * d / (4.0 * lh);
      g = -sgn * d / (2.0 * lh) * inv_h;
    } else if (a > lh) {
      w = 1.0 - a;
      g = -sgn * inv_h;
    } else {
      w = 1.0 - (xi * xi + lh * lh) / (2.0 * lh);
      g = -xi / lh * inv_h;
    }
  }
  // The particle [x - l, x + l] touches at most three nodes: those of the cell of x and the
  // nearest node of the neighbouring cell.
  static inline int eval(double x, double l, double inv_h, double* w, double* g) noexcept {
    const double s = x * inv_h;
    const double lh = l * inv_h;
    int i0 = static_cast<int>(std::floor(s + 0.5)) - 1;  // nearest node minus one
    if (i0 < 0) i0 = 0;  // the domain never reaches beyond x = 0 (node -1 has weight 0)
    for (int k = 0; k < 3; ++k) node(s - (i0 + k), lh, inv_h, w[k], g[k]);
    return i0;
  }
};

struct BSpline2 {
  static constexpr int K = 3;
  static constexpr const char* name = "bspline2";
  static inline void weights(double s, int ic, double inv_h, double* w, double* g) noexcept {
    // xi_k = s - (ic - 1 + k), |xi_1| <= 1/2.
    const double x1 = s - ic;
    const double a0 = 0.5 - x1;  // 1.5 - |xi_0| with xi_0 = x1 + 1
    const double a2 = 0.5 + x1;  // 1.5 - |xi_2| with xi_2 = x1 - 1
    w[0] = 0.5 * a0 * a0;
    w[1] = 0.75 - x1 * x1;
    w[2] = 0.5 * a2 * a2;
    g[0] = -a0 * inv_h;
    g[1] = -2.0 * x1 * inv_h;
    g[2] = a2 * inv_h;
  }
  // Returns i0 = ic - 1, which is -1 for a particle within h/2 of the fixed end: the caller
  // folds the ghost node with fold_wall().
  static inline int eval(double x, double /*l*/, double inv_h, double* w, double* g) noexcept {
    const double s = x * inv_h;
    const int ic = static_cast<int>(std::floor(s + 0.5));
    weights(s, ic, inv_h, w, g);
    return ic - 1;
  }
  // Fold ghost node -1 (weights index 0) into node 1 (index 2 after the shift): velocity-like
  // weights w1' = w1 - w_{-1}, mass weight w1 + w_{-1}. Returns the new i0 = 0 and the extra
  // mass weight 2 w_{-1} of node 1 in *mass_extra.
  static inline int fold_wall(double* w, double* g, double* mass_extra) noexcept {
    const double wg = w[0], gg = g[0];
    w[0] = w[1];
    g[0] = g[1];
    w[1] = w[2] - wg;
    g[1] = g[2] - gg;
    w[2] = 0.0;
    g[2] = 0.0;
    *mass_extra = 2.0 * wg;
    return 0;
  }
};

}  // namespace smawave::mpm
