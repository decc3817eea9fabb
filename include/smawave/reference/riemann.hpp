#pragma once
// Riemann problems of the p-system of the rod (paper eqs. 63-68), Lagrangian coordinate X:
//     eps_t = v_X,    rho v_t = sigma(eps)_X,
// for a piecewise-linear, strictly increasing but non-convex sigma(eps) (the polygon).
//
// Entropy solution (Oleinik / Liu): a wave of either family runs from its "ahead" state
// (the state it moves into) to its "behind" state. Along eps from ahead to behind it follows the
// upper concave hull of sigma when eps increases (loading in tension), the lower convex hull
// when eps decreases. Every hull edge is one front with speed sqrt(d sigma / (rho d eps)): on
// the polygon a fan of the true curve is a sequence of small fronts that follow the curve, and a
// shock bridges the curve where the hull does. Across a front of family -1 (moving towards
// x = 0) [v] = c [eps], of family +1 [v] = -c [eps] ([.] = right minus left).
// Velocity integral along the hull: W(a, b) = sum over edges sign(b - a) sqrt(dsig deps / rho).
// The middle state solves v_l + W(eps_l, eps_m) = v_r - W(eps_r, eps_m) (both sides monotone).
//
// Boundary problems have the same signature: a Side is a state or a boundary condition
// (velocity or traction). left = boundary: only family +1 waves (x = 0, e.g. the fixed end
// v = 0: the reflection); right = boundary: only family -1 waves (the loaded end x = L).
#include <functional>
#include <vector>

#include "smawave/reference/backbone.hpp"

namespace smawave::reference {

struct State {
  double eps = 0.0;  // strain
  double v = 0.0;    // m/s, particle velocity
};

struct Side {
  enum class Kind { state, velocity, traction };
  Kind kind = Kind::state;
  State state;        // Kind::state
  double value = 0.0; // m/s (velocity) or Pa (traction)
  static Side of(State s) { return {Kind::state, s, 0.0}; }
  static Side velocity(double v) { return {Kind::velocity, {}, v}; }
  static Side traction(double s) { return {Kind::traction, {}, s}; }
};

// One discontinuity of the polygon solution.
struct Front {
  int family = -1;            // -1: moves towards x = 0 (speed -c); +1: towards x = L
  double speed = 0.0;         // m/s, signed
  State left, right;
  Stage stage = Stage::mixed; // stage of the polygon segments it spans; mixed = composite
  bool follows_curve = true;  // true: one polygon edge (part of a fan); false: bridging shock
  // Ahead / behind (the state the front moves into / leaves behind).
  const State& ahead() const noexcept { return family < 0 ? left : right; }
  const State& behind() const noexcept { return family < 0 ? right : left; }
};

struct RiemannSolution {
  State left, middle, right;   // for a boundary side, the boundary state
  std::vector<Front> fronts;   // in spatial order (increasing speed)
  // Self-similar solution at xi = x / t.
  State sample(double xi) const;
};

// The hull edge sequence from `ahead` to `behind` (both on the polygon), as vertex strains.
std::vector<double> hull_path(const Curve& curve, double ahead, double behind);
// Velocity integral W(ahead, behind) along the hull (m/s), signed like behind - ahead.
double velocity_integral(const Curve& curve, double density, double ahead, double behind);

// The entropy (Liu) solver on the polygon, and the linearised acoustic solver (tangent speed of
// the left state's segment, linear in eps: a check for the elastic case), same signature.
RiemannSolution riemann_exact(const Curve& curve, double density, const Side& left,
                              const Side& right);
RiemannSolution riemann_acoustic(const Curve& curve, double density, const Side& left,
                                 const Side& right);
using RiemannSolver =
    std::function<RiemannSolution(const Curve&, double, const Side&, const Side&)>;

}  // namespace smawave::reference
