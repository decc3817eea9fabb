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
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include <algorithm>
#include <cmath>

namespace smawave::mpm {

struct Linear {
  static constexpr int K = 2;
  static constexpr bool domains = false;  // the particle half-length l is not used
  static constexpr bool smooth = false;   // gradients jump when a particle crosses a node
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
  // The particle domains [x - l, x + l] tile the rod: the kernel tracks their n + 1 corners
  // (Kernel::corners), so that they stay contiguous.
  static constexpr bool domains = true;
  static constexpr bool smooth = true;  // continuous weight gradients
  static constexpr const char* name = "gimp";
  // The particle [x - l, x + l] touches at most three nodes n - 1, n, n + 1 with n the
  // nearest node. With xi = x/h - n in [-1/2, 1/2] and lh = l/h <= 1/2, the closed forms are
  //   S_{n+1} = xi if xi >= lh, (lh + xi)^2 / (4 lh) if |xi| < lh, else 0 (mirror for n - 1),
  //   S_n = 1 - S_{n-1} - S_{n+1} (partition of unity), likewise for the gradients.
  // Branch-free (min/max): with 2 particles per cell the centres sit at xi = +-lh, exactly
  // where the cases switch, and the branches of the case form were unpredictable. With
  // u = max(0, lh + xi) and c = min(u, 2 lh): S_{n+1} = c^2 / (4 lh) + (u - c), its gradient
  // c / (2 lh) / h (the same three cases).
  static inline int eval(double x, double l, double inv_h, double* w, double* g) noexcept {
    const double s = x * inv_h;
    const double lh = l * inv_h;
    const int n = static_cast<int>(s + 0.5);  // floor(s + 1/2): the kernel keeps x >= 0
    const double xi = s - static_cast<double>(n);
    const double inv4 = 0.25 / lh, l2 = 2.0 * lh;
    const double ur = std::max(0.0, lh + xi), cr = std::min(ur, l2);
    const double ul = std::max(0.0, lh - xi), cl = std::min(ul, l2);
    const double wr = cr * cr * inv4 + (ur - cr), gr = 2.0 * cr * inv4;
    const double wl = cl * cl * inv4 + (ul - cl), gl = -2.0 * cl * inv4;
    const int i0 = n - 1;
    if (i0 < 0) [[unlikely]] {
      // Nearest node is the fixed end: node -1 has no weight (the domain stays in x >= 0).
      w[0] = 1.0 - wr;
      g[0] = -gr * inv_h;
      w[1] = wr;
      g[1] = gr * inv_h;
      w[2] = 0.0;
      g[2] = 0.0;
      return 0;
    }
    w[0] = wl;
    w[1] = 1.0 - wl - wr;
    w[2] = wr;
    g[0] = gl * inv_h;
    g[1] = -(gl + gr) * inv_h;
    g[2] = gr * inv_h;
    return i0;
  }
  // Two particles at once (x[0..1], l[0..1]; w, g: 2 K values, i0: 2): the same operations as
  // eval(), lane by lane in one SSE2 register (x86-64's baseline), so the same values bit for
  // bit; a particle whose nearest node is the fixed end is done again by eval(). (The scalar
  // eval() is ~50 instructions per particle, a sixth of the elastic rod's step; the pair ~22 per
  // particle. docs/perf/mpm.md, session 10.)
  static inline void eval_pair(const double* x, const double* l, double inv_h, double* w, double* g, int* i0) noexcept {
#if defined(__SSE2__)
    const __m128d ih = _mm_set1_pd(inv_h), zero = _mm_setzero_pd();
    const __m128d s = _mm_mul_pd(_mm_loadu_pd(x), ih);
    const __m128d lh = _mm_mul_pd(_mm_loadu_pd(l), ih);
    const __m128i n = _mm_cvttpd_epi32(_mm_add_pd(s, _mm_set1_pd(0.5)));  // s + 1/2 > 0: floor
    const __m128d xi = _mm_sub_pd(s, _mm_cvtepi32_pd(n));
    const __m128d inv4 = _mm_div_pd(_mm_set1_pd(0.25), lh), l2 = _mm_mul_pd(_mm_set1_pd(2.0), lh);
    // std::max(0.0, u) = u > 0 ? u : 0 = maxpd(u, 0); std::min(u, l2) = l2 < u ? l2 : u = minpd(l2, u).
    const __m128d ur = _mm_max_pd(_mm_add_pd(lh, xi), zero), cr = _mm_min_pd(l2, ur);
    const __m128d ul = _mm_max_pd(_mm_sub_pd(lh, xi), zero), cl = _mm_min_pd(l2, ul);
    const __m128d wr = _mm_add_pd(_mm_mul_pd(_mm_mul_pd(cr, cr), inv4), _mm_sub_pd(ur, cr));
    const __m128d gr = _mm_mul_pd(_mm_mul_pd(_mm_set1_pd(2.0), cr), inv4);
    const __m128d wl = _mm_add_pd(_mm_mul_pd(_mm_mul_pd(cl, cl), inv4), _mm_sub_pd(ul, cl));
    const __m128d gl = _mm_mul_pd(_mm_mul_pd(_mm_set1_pd(-2.0), cl), inv4);
    const __m128d w1 = _mm_sub_pd(_mm_sub_pd(_mm_set1_pd(1.0), wl), wr);
    const __m128d g0 = _mm_mul_pd(gl, ih), g2 = _mm_mul_pd(gr, ih);
    // -(gl + gr) * inv_h: the sign flipped exactly (xor of the sign bit), as the scalar negation.
    const __m128d g1 = _mm_mul_pd(_mm_xor_pd(_mm_add_pd(gl, gr), _mm_set1_pd(-0.0)), ih);
    // Lane 0 to d[0..2], lane 1 to d[3..5].
    auto put = [](double* d, __m128d a, __m128d b, __m128d c) {
      _mm_storel_pd(d, a);
      _mm_storel_pd(d + 1, b);
      _mm_storel_pd(d + 2, c);
      _mm_storeh_pd(d + K, a);
      _mm_storeh_pd(d + K + 1, b);
      _mm_storeh_pd(d + K + 2, c);
    };
    put(w, wl, w1, wr);
    put(g, g0, g1, g2);
    i0[0] = _mm_cvtsi128_si32(n) - 1;
    i0[1] = _mm_cvtsi128_si32(_mm_shuffle_epi32(n, 1)) - 1;
    for (int q = 0; q < 2; ++q)
      if (i0[q] < 0) [[unlikely]]
        i0[q] = eval(x[q], l[q], inv_h, w + K * q, g + K * q);
#else
    for (int q = 0; q < 2; ++q) i0[q] = eval(x[q], l[q], inv_h, w + K * q, g + K * q);
#endif
  }
  // Weights of a surface point (a traction) at x: the limit l -> 0 of S_ip, the hats, which is
  // what the internal force of a uniform stress sums to at the rod's end
  // (sum_p V_p g_ip = A int dS_i/dX = A N_i(end)).
  static inline int surface(double x, double inv_h, double* w) noexcept {
    double g[Linear::K];
    w[2] = 0.0;
    return Linear::eval(x, 0.0, inv_h, w, g);
  }
};

struct BSpline2 {
  static constexpr int K = 3;
  static constexpr bool domains = false;
  static constexpr bool smooth = true;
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
  // Weights of a surface point (a traction) at x: the spline itself (a point of the rod's end
  // far from the wall, so no folding).
  static inline int surface(double x, double inv_h, double* w) noexcept {
    double g[K];
    return eval(x, 0.0, inv_h, w, g);
  }
};

}  // namespace smawave::mpm
