#pragma once
// The semi-discrete rod of the MOL solver: a conservative finite-volume discretisation of
//     eps_t = v_X,    rho v_t = sigma_X,    sigma_t = E(n) (eps_t - eps_in_t)   (hypoelastic)
// with the constitutive rates of every cell (Model1D) in the same ODE system.
//
// Cells i = 0..N-1 of width dx, centres x_i = (i + 1/2) dx; x = 0 is the fixed end (v = 0),
// x = L the loaded end (traction or velocity). The flux at every face is the solution of the
// local elastic Riemann problem (impedances Z = rho c of the two cells):
//     v*     = (sR - sL + ZL vL + ZR vR) / (ZL + ZR)
//     sigma* = (ZR sL + ZL sR + ZL ZR (vR - vL)) / (ZL + ZR)
// First order (godunov): face states are cell averages. Second order (muscl): face states are
// reconstructed from limited slopes of the characteristic variables w+- = sigma -+ Z v of each
// cell (minmod, mc, van Leer, superbee, or hybrid: superbee where no cell of the stencil has
// flowed, van Leer elsewhere), so no new extrema appear at a shock. The end faces take the
// boundary condition through the outgoing characteristic. Each cell's strain rate is
// D_i = (v*_{i+1/2} - v*_{i-1/2}) / dx, which drives its constitutive law.
//
// Splitting used by the integrators:
//   wave (explicit, non-stiff):  eps_t = D, v_t = (s*_+ - s*_-)/(rho dx), sigma_t = E(n) D,
//                                external work W_t = A s*_L v*_L
//   relax (implicit, stiff, cell-local): sigma_t = -E(n)(eps_tr_t + eps_p_t), internal rates,
//                                dissipated energy and hypoelastic work rates.
// Layout of the state vector: cell-major; per cell [sigma, (eps_tr, a), (eps_p, b, R), v, (eps)]
// with only the active flows' unknowns; an elastic scene carries [sigma, v] only. The
// constitutive block of a cell (sigma and its internal variables) is contiguous: [0, nblock).
// Trailing scalars: W, then (inelastic scenes) dissipated D and hypoelastic work H.
#include <array>
#include <string>
#include <vector>

#include "smawave/material/model.hpp"
#include "smawave/scene/scene.hpp"

namespace smawave::mol {

using Scheme = MolScheme;  // solver.mol_scheme: godunov (1st order) or muscl
class RodSystem;
// A MUSCL limiter's two kernels, the kernels column of its registry entry (mol_limiters(),
// rod_system.cpp): the face states of every cell, and the elastic scene's face invariants.
struct LimiterKernels {
  void (RodSystem::*reconstruct)(const double* y, double g);
  void (RodSystem::*fluxes_elastic)(double g, const double* y);
};

struct Layout {
  int cells = 0;
  int per_cell = 2;            // unknowns per cell
  int nblock = 1;              // constitutive block size (sigma + active internal variables)
  int iv = 1;                  // position of v in a cell
  int ieps = -1;               // position of the total strain (inelastic scenes only)
  std::array<int, 6> model_index{};  // block position -> State1D component
  int nglobal = 1;             // trailing scalars: W (and D, H)
  long size() const noexcept { return static_cast<long>(cells) * per_cell + nglobal; }
  long iW() const noexcept { return static_cast<long>(cells) * per_cell; }
  bool inelastic() const noexcept { return ieps >= 0; }
};

class RodSystem {
 public:
  explicit RodSystem(const Scene& scene);

  const Layout& layout() const noexcept { return lay_; }
  const Model1D& model() const noexcept { return model_; }
  const Scene& scene() const noexcept { return scene_; }
  double dx() const noexcept { return dx_; }
  double max_speed() const noexcept { return cmax_; }
  // Largest stable explicit step of the wave part: cfl * dx / c_max.
  double stable_step() const noexcept { return cfl_ * dx_ / cmax_; }
  // The largest characteristic speed sqrt(E(n)/rho) over the cells of the state y (the current
  // tangent moduli; E_A everywhere in a scene without transformation).
  double current_max_speed(const double* y) const noexcept;
  double cfl() const noexcept { return cfl_; }
  std::string method_tag() const;  // "godunov" | "muscl-mc" | ...

  // Loading: piecewise-constant histories are held at the value of the current segment, so that a
  // stage evaluated exactly at the jump time still sees the segment's value.
  void set_segment(double t_begin, double t_end);
  double load(double t) const noexcept;

  // Right-hand sides (y, ydot of layout().size()). full = wave + relax.
  void rhs_full(double t, const double* y, double* ydot);
  void rhs_wave(double t, const double* y, double* ydot);
  void rhs_relax(double t, const double* y, double* ydot);
  // The relaxation Jacobian of every cell, nblock x nblock row-major per cell (analytic,
  // Model1D::jacobian). active[i] = 0 where the cell is elastic (its block is zero).
  void relax_jacobian(double t, const double* y, std::vector<double>& J,
                      std::vector<unsigned char>& active);

  // Read back.
  State1D cell_state(const double* y, int i) const noexcept;
  void set_cell_state(double* y, int i, const State1D& st) const noexcept;
  double strain(const double* y, int i) const noexcept;
  double stress(const double* y, int i) const noexcept { return y[i * lay_.per_cell]; }
  double velocity(const double* y, int i) const noexcept { return y[i * lay_.per_cell + lay_.iv]; }
  double kinetic(const double* y) const noexcept;
  double stored(const double* y) const noexcept;

  // Absolute tolerances per component (scaled per kind of unknown).
  void fill_atol(double* atol) const;
  // Counters (for statistics): cell updates through each RHS.
  long wave_evals = 0, relax_evals = 0, jac_evals = 0;

  // The limiters' kernels (LimiterKernels), one template per limiter function object; hybrid
  // is superbee except near cells that have flowed, where it is van Leer.
  template <class Lim>
  void reconstruct_by(const double* y, double g);
  template <class Lim>
  void fluxes_elastic_by(double g, const double* y);
  void reconstruct_hybrid(const double* y, double g);

 private:
  void modulus_and_impedance(const double* y);
  void reconstruct(const double* y, double g);
  template <class Lim>
  void reconstruct_with(const Lim& lim, const double* y, double g);
  template <class Lim>
  void reconstruct_at(const Lim& lim, const double* y, double g, int i) noexcept;
  void neighbours(const double* y, double g, int i, double& sm, double& vm, double& sp,
                  double& vp) const noexcept;
  // Cell i carries inelastic strain (eps_tr or eps_p nonzero): it has flowed at some time.
  bool has_flowed(const double* y, int i) const noexcept;
  void fluxes(double t, const double* y);  // fills vstar_, sstar_, D_
  // The same on an elastic scene with MUSCL (one impedance Z_A everywhere): each face takes the
  // left-going invariant sigma + Z v of its right cell and the right-going sigma - Z v of its
  // left cell, reconstructed straight from the limited characteristic slopes (no face states).
  template <class Lim>
  void fluxes_elastic(const Lim& lim, double g, const double* y);

  Scene scene_;
  Model1D model_;
  Layout lay_;
  Scheme scheme_ = Scheme::muscl;
  const LimiterKernels* limiter_ = nullptr;  // from the limiter's registry entry
  bool traction_ = true;
  bool ramp_ = false;
  bool local_rate_ = false;
  int itr_ = -1, ip_ = -1;  // positions of eps_tr and eps_p in a cell (-1: not carried)
  double dx_ = 0, rho_ = 0, area_ = 1, cfl_ = 0.5, cmax_ = 0;
  double seg_value_ = 0.0;
  double stress_scale_ = 1.0;
  std::vector<double> E_, Z_, iZ_, izsum_, sL_, sR_, vL_, vR_, vstar_, sstar_, D_;
};

}  // namespace smawave::mol
