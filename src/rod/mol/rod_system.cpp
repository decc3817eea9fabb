// The semi-discrete rod: see rod_system.hpp for the equations and the layout.
#include "rod_system.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "smawave/core/error.hpp"
#include "smawave/core/units.hpp"
#include "smawave/rod/registry.hpp"

namespace smawave::mol {

namespace {

enum { S = 0, TR = 1, A = 2, P = 3, B = 4, R = 5 };

// "auto" (the default): superbee on an elastic scene, van Leer as soon as a flow is switched on
// (docs/mol.md, "Limiter").
MolLimiter resolved_limiter(const Scene& s) {
  if (s.solver.mol_limiter != MolLimiter::automatic) return s.solver.mol_limiter;
  return s.physics.elastic() ? MolLimiter::superbee : MolLimiter::vanleer;
}

}  // namespace

RodSystem::RodSystem(const Scene& scene)
    : scene_(scene), model_(scene.material, scene.physics) {
  const auto& g = scene.rod;
  // The case load checks rod.cells >= 2 for MOL and positive length, density and cfl; a scene
  // built in code that skipped it is a programming error.
  if (g.cells < 2 || !(g.length > 0.0) || !(g.density > 0.0) || !(g.cfl > 0.0) || !(scene.output.end_time > 0.0))
    throw InternalError("RodSystem: the scene's rod or end time was not checked (io::load_case checks them)");
  scheme_ = scene.solver.mol_scheme;
  limiter_ = entry_of(mol_limiters(), resolved_limiter(scene)).kernels;
  traction_ = scene.loading.kind == LoadKind::traction;
  ramp_ = scene.loading.history.ramp();
  local_rate_ = scene.material.rate_source == RateSource::local;
  dx_ = g.length / g.cells;
  rho_ = g.density;
  area_ = g.area;
  cfl_ = g.cfl;
  const auto& m = scene.material;
  const double Emax = scene.physics.transformation ? std::max(m.E_A, m.E_M) : m.E_A;
  cmax_ = units::bar_speed(Emax, rho_);

  // Layout: [sigma, (eps_tr, a), (eps_p, b, R), v, (eps)].
  lay_.cells = g.cells;
  int k = 0;
  lay_.model_index[k++] = S;
  if (scene.physics.transformation) { lay_.model_index[k++] = TR; lay_.model_index[k++] = A; }
  if (scene.physics.plasticity) {
    lay_.model_index[k++] = P; lay_.model_index[k++] = B; lay_.model_index[k++] = R;
  }
  lay_.nblock = k;
  for (int j = 0; j < k; ++j) {
    if (lay_.model_index[j] == TR) itr_ = j;
    if (lay_.model_index[j] == P) ip_ = j;
  }
  lay_.iv = k;
  if (scene.physics.elastic()) {
    lay_.per_cell = k + 1;
    lay_.ieps = -1;
    lay_.nglobal = 1;
  } else {
    lay_.ieps = k + 1;
    lay_.per_cell = k + 2;
    lay_.nglobal = 3;
  }

  const double Smax = scene.loading.history.max_abs();
  const double ZA = units::impedance(m.E_A, rho_);
  stress_scale_ = traction_ ? Smax : ZA * Smax;
  if (!(stress_scale_ > 0.0)) stress_scale_ = 1e6;

  const std::size_t n = static_cast<std::size_t>(g.cells);
  E_.assign(n, m.E_A);
  Z_.assign(n, ZA);
  iZ_.assign(n, 1.0 / ZA);
  izsum_.assign(n, 1.0 / (ZA + ZA));
  sL_.assign(n, 0.0); sR_.assign(n, 0.0); vL_.assign(n, 0.0); vR_.assign(n, 0.0);
  vstar_.assign(n + 1, 0.0); sstar_.assign(n + 1, 0.0);
  D_.assign(n, 0.0);
  set_segment(0.0, scene.output.end_time);
}

std::string RodSystem::method_tag() const {
  if (scheme_ == Scheme::godunov) return name_of(scheme_);
  return name_of(scheme_) + "-" + name_of(resolved_limiter(scene_));  // "muscl-vanleer", ...
}

void RodSystem::set_segment(double t_begin, double t_end) {
  seg_value_ = scene_.loading.history.value(0.5 * (t_begin + t_end));
}

double RodSystem::load(double t) const noexcept {
  return ramp_ ? scene_.loading.history.value(t) : seg_value_;
}

void RodSystem::modulus_and_impedance(const double* y) {
  if (!lay_.inelastic() || !scene_.physics.transformation) return;  // E = E_A everywhere
  const int N = lay_.cells, m = lay_.per_cell;
  const auto& p = scene_.material;
  const double ZA = std::sqrt(rho_ * p.E_A), iZA = 1.0 / ZA;
  for (int i = 0; i < N; ++i) {
    const double n = std::clamp(std::abs(y[i * m + 1]) / p.eps_m, 0.0, 1.0);
    if (n == 0.0) {  // untransformed (most cells ahead of the transformation front)
      E_[i] = p.E_A; Z_[i] = ZA; iZ_[i] = iZA;
      continue;
    }
    const double E = (1.0 - n) * p.E_A + n * p.E_M;
    E_[i] = E;
    Z_[i] = std::sqrt(rho_ * E);
    iZ_[i] = 1.0 / Z_[i];
  }
  for (int j = 1; j < N; ++j) izsum_[j] = 1.0 / (Z_[j - 1] + Z_[j]);
}

namespace {

// The limiters as function objects, so that the reconstruction loop inlines one of them. They
// are written without branches and without sign tests: min/max by value (std::min/max return
// references), the sign test folded into a max with 0 of b times the sign of a (negative when
// a and b differ in sign). g++ 12 vectorises the reconstruction loops with them (with a select
// on a * b > 0 it reports "control flow in loop"). Same values as the textbook forms.
inline double vmin(double a, double b) noexcept { return b < a ? b : a; }  // as std::min
inline double vmax(double a, double b) noexcept { return a < b ? b : a; }  // as std::max
struct Minmod {
  double operator()(double a, double b) const noexcept {
    const double x = std::abs(a), y = std::copysign(1.0, a) * b;
    return std::copysign(vmax(0.0, vmin(x, y)), a);
  }
};
struct Mc {
  double operator()(double a, double b) const noexcept {
    const double c = 0.5 * (a + b);
    const double m2 = 2.0 * vmax(0.0, vmin(std::abs(a), std::copysign(1.0, a) * b));
    return std::copysign(vmin(std::abs(c), m2), c);
  }
};
struct Superbee {
  // max(minmod(2a, b), minmod(a, 2b)): the most compressive TVD limiter.
  double operator()(double a, double b) const noexcept {
    const double x = std::abs(a), y = std::copysign(1.0, a) * b;
    return std::copysign(vmax(0.0, vmax(vmin(2.0 * x, y), vmin(x, 2.0 * y))), a);
  }
};
struct VanLeer {
  // 2ab/(a+b) where a, b have one sign, 0 otherwise: (a|b| + |a|b) / (|a| + |b|).
  double operator()(double a, double b) const noexcept {
    const double q = vmax(std::numeric_limits<double>::min(), std::abs(a) + std::abs(b));
    return (a * std::abs(b) + std::abs(a) * b) / q;
  }
};

// Limited characteristic reconstruction of one cell from its neighbours (s, v) -/+.
template <class Lim>
inline void reconstruct_cell(const Lim& lim, double sm, double vm, double s, double v, double sp,
                             double vp, double Z, double iZ, double& sl, double& sr, double& vl,
                             double& vr) noexcept {
  const double dsl = s - sm, dvl = v - vm, dsr = sp - s, dvr = vp - v;
  const double wp = lim(dsl - Z * dvl, dsr - Z * dvr);  // w+ = sigma - Z v
  const double wm = lim(dsl + Z * dvl, dsr + Z * dvr);  // w- = sigma + Z v
  const double ds = 0.25 * (wp + wm);                    // half of the sigma slope
  const double dv = 0.25 * (wm - wp) * iZ;               // half of the v slope
  sl = s - ds; sr = s + ds;
  vl = v - dv; vr = v + dv;
}

}  // namespace

// The neighbours of cell i, with the ghosts: a mirror at the fixed wall (i = 0); at the loaded
// end (i = N-1) a mirror about the applied traction or the applied velocity.
inline void RodSystem::neighbours(const double* y, double g, int i, double& sm, double& vm,
                                  double& sp, double& vp) const noexcept {
  const int N = lay_.cells, m = lay_.per_cell, iv = lay_.iv;
  const double* c = y + i * m;
  if (i > 0) { sm = c[-m]; vm = c[iv - m]; }
  else { sm = c[0]; vm = -c[iv]; }
  if (i < N - 1) { sp = c[m]; vp = c[m + iv]; }
  else {
    sp = traction_ ? 2.0 * g - c[0] : c[0];
    vp = traction_ ? c[iv] : 2.0 * g - c[iv];
  }
}

template <class Lim>
void RodSystem::reconstruct_at(const Lim& lim, const double* y, double g, int i) noexcept {
  double sm, vm, sp, vp;
  neighbours(y, g, i, sm, vm, sp, vp);
  const double* c = y + i * lay_.per_cell;
  reconstruct_cell(lim, sm, vm, c[0], c[lay_.iv], sp, vp, Z_[i], iZ_[i], sL_[i], sR_[i], vL_[i], vR_[i]);
}

namespace {
// The interior cells 1..N-2. M > 0: the cell stride known at compile time (the elastic layout
// [sigma, v], M = 2, IV = 1), so that g++ vectorises the loop (interleaved loads); M = 0: the
// run-time stride m and velocity index iv of an inelastic layout.
template <int M, int IV, class Lim>
__attribute__((noinline)) void reconstruct_interior(const Lim& lim, const double* __restrict y, int N, int m, int iv,
                          const double* __restrict Z, const double* __restrict iZ,
                          double* __restrict sL, double* __restrict sR, double* __restrict vL,
                          double* __restrict vR) noexcept {
  if constexpr (M > 0) { m = M; iv = IV; }
  for (int i = 1; i < N - 1; ++i) {
    const double* c = y + i * m;
    reconstruct_cell(lim, c[-m], c[iv - m], c[0], c[iv], c[m], c[m + iv], Z[i], iZ[i], sL[i],
                     sR[i], vL[i], vR[i]);
  }
}
}  // namespace

template <class Lim>
void RodSystem::reconstruct_with(const Lim& lim, const double* y, double g) {
  const int N = lay_.cells, m = lay_.per_cell, iv = lay_.iv;
  reconstruct_at(lim, y, g, 0);  // the end cells are peeled: no ghost tests in the loop
  if (m == 2 && iv == 1)
    reconstruct_interior<2, 1>(lim, y, N, m, iv, Z_.data(), iZ_.data(), sL_.data(), sR_.data(),
                               vL_.data(), vR_.data());
  else
    reconstruct_interior<0, 0>(lim, y, N, m, iv, Z_.data(), iZ_.data(), sL_.data(), sR_.data(),
                               vL_.data(), vR_.data());
  reconstruct_at(lim, y, g, N - 1);
}

namespace {
// fluxes_elastic's interior cells 1..N-2 of the [sigma, v] layout: the invariants at the faces,
// A_i = (sigma + Z v)_i - wm_i / 2 at the left face, B_i = (sigma - Z v)_i + wp_i / 2 at the
// right face (wm, wp the limited slopes of sigma + Z v and sigma - Z v; the same values as
// sL + Z vL and sR - Z vR of reconstruct_cell). Not inlined, to keep the __restrict.
template <class Lim>
__attribute__((noinline)) void invariants_interior(const Lim& lim, const double* __restrict y, int N,
                                                   double Z, double* __restrict A,
                                                   double* __restrict B) noexcept {
  for (int i = 1; i < N - 1; ++i) {
    const double* c = y + 2 * i;
    const double sm = c[-2], vm = c[-1], s = c[0], v = c[1], sp = c[2], vp = c[3];
    const double dsl = s - sm, dvl = v - vm, dsr = sp - s, dvr = vp - v;
    const double wp = lim(dsl - Z * dvl, dsr - Z * dvr);
    const double wm = lim(dsl + Z * dvl, dsr + Z * dvr);
    A[i] = (s + Z * v) - 0.5 * wm;
    B[i] = (s - Z * v) + 0.5 * wp;
  }
}
}  // namespace

template <class Lim>
void RodSystem::fluxes_elastic(const Lim& lim, double g, const double* y) {
  const int N = lay_.cells;
  const double Z = Z_[0];
  double* A = sL_.data();  // reused as the face invariants
  double* B = sR_.data();
  // The end cells with their ghosts, as reconstruct() does them.
  reconstruct_at(lim, y, g, 0);
  const double A0 = sL_[0] + Z * vL_[0], B0 = sR_[0] - Z * vR_[0];
  reconstruct_at(lim, y, g, N - 1);
  const double AN = sL_[N - 1] + Z * vL_[N - 1], BN = sR_[N - 1] - Z * vR_[N - 1];
  invariants_interior(lim, y, N, Z, A, B);
  A[0] = A0; B[0] = B0;
  A[N - 1] = AN; B[N - 1] = BN;
  double* __restrict vs = vstar_.data();
  double* __restrict ss = sstar_.data();
  const double h = 0.5 / Z;  // 1 / (Z_L + Z_R)
  vs[0] = 0.0;  // fixed end
  ss[0] = A[0];
  for (int j = 1; j < N; ++j) {
    ss[j] = 0.5 * (A[j] + B[j - 1]);
    vs[j] = (A[j] - B[j - 1]) * h;
  }
  if (traction_) { ss[N] = g; vs[N] = (g - B[N - 1]) / Z; }
  else { vs[N] = g; ss[N] = B[N - 1] + Z * g; }
  const double idx = 1.0 / dx_;
  double* __restrict D = D_.data();
  for (int i = 0; i < N; ++i) D[i] = (vs[i + 1] - vs[i]) * idx;
}

bool RodSystem::has_flowed(const double* y, int i) const noexcept {
  const double* c = y + i * lay_.per_cell;
  return (itr_ >= 0 && c[itr_] != 0.0) || (ip_ >= 0 && c[ip_] != 0.0);
}

void RodSystem::reconstruct(const double* y, double g) {
  const int N = lay_.cells, m = lay_.per_cell, iv = lay_.iv;
  if (scheme_ == Scheme::godunov) {
    for (int i = 0; i < N; ++i) {
      sL_[i] = sR_[i] = y[i * m];
      vL_[i] = vR_[i] = y[i * m + iv];
    }
    return;
  }
  (this->*limiter_->reconstruct)(y, g);
}

template <class Lim>
void RodSystem::reconstruct_by(const double* y, double g) {
  reconstruct_with(Lim{}, y, g);
}

template <class Lim>
void RodSystem::fluxes_elastic_by(double g, const double* y) {
  fluxes_elastic(Lim{}, g, y);
}

void RodSystem::reconstruct_hybrid(const double* y, double g) {
  // Superbee where the cell and its neighbours have never flowed, van Leer where any of them
  // carries inelastic strain (docs/mol.md, "Limiter").
  reconstruct_with(Superbee{}, y, g);
  if (!lay_.inelastic()) return;
  bool prev = false, cur = has_flowed(y, 0);
  for (int i = 0; i < lay_.cells; ++i) {
    const bool next = i + 1 < lay_.cells && has_flowed(y, i + 1);
    if (prev || cur || next) reconstruct_at(VanLeer{}, y, g, i);
    prev = cur;
    cur = next;
  }
}

namespace {
template <class Lim>
constexpr LimiterKernels kKernels{&RodSystem::reconstruct_by<Lim>, &RodSystem::fluxes_elastic_by<Lim>};
// hybrid is superbee on an elastic scene: nothing has flowed.
constexpr LimiterKernels kHybrid{&RodSystem::reconstruct_hybrid, &RodSystem::fluxes_elastic_by<Superbee>};
// The MUSCL limiters: {id, name, kernels}; "auto" resolves to one of them (resolved_limiter).
constexpr MolLimiterEntry kLimiters[] = {
    {MolLimiter::minmod, "minmod", &kKernels<Minmod>},       {MolLimiter::mc, "mc", &kKernels<Mc>},
    {MolLimiter::vanleer, "vanleer", &kKernels<VanLeer>},    {MolLimiter::superbee, "superbee", &kKernels<Superbee>},
    {MolLimiter::hybrid, "hybrid", &kHybrid},                {MolLimiter::automatic, "auto", nullptr}};
}  // namespace

void RodSystem::fluxes(double t, const double* y) {
  const int N = lay_.cells;
  const double g = load(t);
  if (!lay_.inelastic() && scheme_ == Scheme::muscl && N >= 3) {
    (this->*limiter_->fluxes_elastic)(g, y);
    return;
  }
  modulus_and_impedance(y);
  reconstruct(y, g);
  const double* __restrict Z = Z_.data();
  const double* __restrict izs = izsum_.data();
  const double* __restrict sL = sL_.data();
  const double* __restrict sR = sR_.data();
  const double* __restrict vL = vL_.data();
  const double* __restrict vR = vR_.data();
  double* __restrict vs = vstar_.data();
  double* __restrict ss = sstar_.data();
  // Fixed end: v* = 0, the left-going invariant sigma + Z v comes from cell 0.
  vs[0] = 0.0;
  ss[0] = sL[0] + Z[0] * vL[0];
  for (int j = 1; j < N; ++j) {
    const double ZL = Z[j - 1], ZR = Z[j];
    const double sl = sR[j - 1], vl = vR[j - 1], sr = sL[j], vr = vL[j];
    const double inv = izs[j];  // 1 / (ZL + ZR)
    vs[j] = (sr - sl + ZL * vl + ZR * vr) * inv;
    ss[j] = (ZR * sl + ZL * sr + ZL * ZR * (vr - vl)) * inv;
  }
  // Loaded end: the right-going invariant sigma - Z v comes from cell N-1.
  const double Zl = Z[N - 1], sl = sR[N - 1], vl = vR[N - 1];
  if (traction_) { ss[N] = g; vs[N] = vl + (g - sl) / Zl; }
  else { vs[N] = g; ss[N] = sl + Zl * (g - vl); }
  const double idx = 1.0 / dx_;
  double* __restrict D = D_.data();
  for (int i = 0; i < N; ++i) D[i] = (vs[i + 1] - vs[i]) * idx;
}

void RodSystem::rhs_wave(double t, const double* y, double* ydot) {
  fluxes(t, y);
  const int N = lay_.cells, m = lay_.per_cell, iv = lay_.iv, ie = lay_.ieps;
  const double a = 1.0 / (rho_ * dx_);
  const double* __restrict E = E_.data();
  const double* __restrict D = D_.data();
  const double* __restrict ss = sstar_.data();
  if (!lay_.inelastic()) {  // [sigma, v] per cell
    for (int i = 0; i < N; ++i) {
      ydot[2 * i] = E[i] * D[i];
      ydot[2 * i + 1] = (ss[i + 1] - ss[i]) * a;
    }
  } else {
    for (int i = 0; i < N; ++i) {
      double* d = ydot + i * m;
      for (int k = 0; k < m; ++k) d[k] = 0.0;
      d[0] = E[i] * D[i];
      d[iv] = (ss[i + 1] - ss[i]) * a;
      d[ie] = D[i];
    }
  }
  const long w = lay_.iW();
  ydot[w] = area_ * sstar_[N] * vstar_[N];
  for (int k = 1; k < lay_.nglobal; ++k) ydot[w + k] = 0.0;
  wave_evals += N;
}

void RodSystem::rhs_relax(double t, const double* y, double* ydot) {
  const int N = lay_.cells, m = lay_.per_cell, nb = lay_.nblock;
  const long w = lay_.iW();
  std::fill(ydot, ydot + lay_.size(), 0.0);
  if (!lay_.inelastic()) return;
  // Under the nominal rate source the internal rates do not depend on the strain rate, and the
  // relaxation part of sigma_t is rates(y, 0).stress exactly; only a local rate needs D.
  if (local_rate_) fluxes(t, y);
  double Dis = 0.0, Hyp = 0.0;
  State1D d;
  for (int i = 0; i < N; ++i) {
    const State1D st = cell_state(y, i);
    const double Di = local_rate_ ? D_[i] : 0.0;
    model_.rates(st, Di, d);
    if (d.eps_tr == 0.0 && d.eps_p == 0.0) continue;  // elastic cell: nothing relaxes
    const auto dv = d.pack();
    double* out = ydot + i * m;
    out[0] = dv[S] - (Di != 0.0 ? model_.modulus(st) * Di : 0.0);
    for (int k = 1; k < nb; ++k) out[k] = dv[lay_.model_index[k]];
    Dis += model_.dissipation_rate(st, Di);
    Hyp += model_.hypoelastic_power(st, Di);
  }
  ydot[w + 1] = area_ * dx_ * Dis;
  ydot[w + 2] = area_ * dx_ * Hyp;
  relax_evals += N;
}

void RodSystem::rhs_full(double t, const double* y, double* ydot) {
  rhs_wave(t, y, ydot);
  if (!lay_.inelastic()) return;
  const int N = lay_.cells, m = lay_.per_cell, nb = lay_.nblock;
  const long w = lay_.iW();
  double Dis = 0.0, Hyp = 0.0;
  State1D d;
  for (int i = 0; i < N; ++i) {
    const State1D st = cell_state(y, i);
    const double Di = local_rate_ ? D_[i] : 0.0;  // D_ is fresh from rhs_wave
    model_.rates(st, Di, d);
    if (d.eps_tr == 0.0 && d.eps_p == 0.0) continue;
    const auto dv = d.pack();
    double* out = ydot + i * m;
    out[0] += dv[S] - (Di != 0.0 ? model_.modulus(st) * Di : 0.0);
    for (int k = 1; k < nb; ++k) out[k] += dv[lay_.model_index[k]];
    Dis += model_.dissipation_rate(st, Di);
    Hyp += model_.hypoelastic_power(st, Di);
  }
  ydot[w + 1] = area_ * dx_ * Dis;
  ydot[w + 2] = area_ * dx_ * Hyp;
  relax_evals += N;
}

void RodSystem::relax_jacobian(double t, const double* y, std::vector<double>& J,
                               std::vector<unsigned char>& active) {
  const int N = lay_.cells, nb = lay_.nblock;
  J.assign(static_cast<std::size_t>(N) * nb * nb, 0.0);
  active.assign(static_cast<std::size_t>(N), 0);
  if (!lay_.inelastic()) return;
  if (local_rate_) fluxes(t, y);
  const auto& p = scene_.material;
  Jacobian6 J6;
  for (int i = 0; i < N; ++i) {
    const State1D st = cell_state(y, i);
    const double Di = local_rate_ ? D_[i] : 0.0;
    if (model_.elastic(st, Di)) continue;
    active[i] = 1;
    model_.jacobian(st, Di, J6);
    if (Di != 0.0) {
      // jacobian() differentiates E(n) D as well; that term belongs to the wave part.
      const double ae = std::abs(st.eps_tr);
      const double dn = (ae > 0.0 && ae < p.eps_m) ? std::copysign(1.0, st.eps_tr) / p.eps_m : 0.0;
      J6[S][TR] -= (p.E_M - p.E_A) * dn * Di;
    }
    double* Jb = J.data() + static_cast<std::size_t>(i) * nb * nb;
    for (int r = 0; r < nb; ++r)
      for (int c = 0; c < nb; ++c) Jb[r * nb + c] = J6[lay_.model_index[r]][lay_.model_index[c]];
  }
  jac_evals += N;
}

State1D RodSystem::cell_state(const double* y, int i) const noexcept {
  State1D st;
  const double* c = y + i * lay_.per_cell;
  double v[6] = {0, 0, 0, 0, 0, 0};
  for (int k = 0; k < lay_.nblock; ++k) v[lay_.model_index[k]] = c[k];
  st = State1D::unpack(v);
  return st;
}

void RodSystem::set_cell_state(double* y, int i, const State1D& st) const noexcept {
  const auto v = st.pack();
  double* c = y + i * lay_.per_cell;
  for (int k = 0; k < lay_.nblock; ++k) c[k] = v[lay_.model_index[k]];
}

double RodSystem::current_max_speed(const double* y) const noexcept {
  const auto& p = scene_.material;
  if (!lay_.inelastic() || !scene_.physics.transformation || p.E_M <= p.E_A)
    return units::bar_speed(p.E_A, rho_);  // E(n) <= E_A: the austenite speed bounds them all
  double emax = 0.0;  // the largest |eps_tr| gives the largest E(n) when E_M > E_A
  for (int i = 0; i < lay_.cells; ++i) emax = std::max(emax, std::abs(y[i * lay_.per_cell + 1]));
  const double n = std::min(emax / p.eps_m, 1.0);
  return units::bar_speed((1.0 - n) * p.E_A + n * p.E_M, rho_);
}

double RodSystem::strain(const double* y, int i) const noexcept {
  if (lay_.inelastic()) return y[i * lay_.per_cell + lay_.ieps];
  return y[i * lay_.per_cell] / scene_.material.E_A;
}

double RodSystem::kinetic(const double* y) const noexcept {
  double k = 0.0;
  for (int i = 0; i < lay_.cells; ++i) {
    const double v = velocity(y, i);
    k += v * v;
  }
  return 0.5 * rho_ * k * dx_ * area_;
}

double RodSystem::stored(const double* y) const noexcept {
  double u = 0.0;
  if (!lay_.inelastic()) {
    for (int i = 0; i < lay_.cells; ++i) u += stress(y, i) * stress(y, i);
    return 0.5 * u / scene_.material.E_A * dx_ * area_;
  }
  for (int i = 0; i < lay_.cells; ++i) u += model_.stored_energy(cell_state(y, i));
  return u * dx_ * area_;
}

void RodSystem::fill_atol(double* atol) const {
  const auto& so = scene_.solver;
  const auto& p = scene_.material;
  const double Z = units::impedance(p.E_A, rho_);
  const double a_s = so.mol_atol_stress > 0.0 ? so.mol_atol_stress : so.atol * stress_scale_;
  const double a_v = so.mol_atol_velocity > 0.0 ? so.mol_atol_velocity : so.atol * stress_scale_ / Z;
  const double a_e = so.mol_atol_strain > 0.0 ? so.mol_atol_strain : so.atol * stress_scale_ / p.E_A;
  const double energy = stress_scale_ * (stress_scale_ / Z) * scene_.output.end_time * area_ *
                        units::bar_speed(p.E_A, rho_);
  std::array<double, 6> comp = {a_s, std::max(a_e, so.atol * p.eps_m), a_s, a_e, a_s, a_s};
  const int N = lay_.cells, m = lay_.per_cell;
  for (int i = 0; i < N; ++i) {
    double* c = atol + i * m;
    for (int k = 0; k < lay_.nblock; ++k) c[k] = comp[lay_.model_index[k]];
    c[lay_.iv] = a_v;
    if (lay_.ieps >= 0) c[lay_.ieps] = a_e;
  }
  for (int k = 0; k < lay_.nglobal; ++k) atol[lay_.iW() + k] = std::max(so.atol, 1e-6) * energy;
}

}  // namespace smawave::mol

namespace smawave {
std::span<const MolLimiterEntry> mol_limiters() { return mol::kLimiters; }
}  // namespace smawave
