// Riemann problems of the p-system on a polygon sigma(eps): see riemann.hpp.
#include "smawave/reference/riemann.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "smawave/core/error.hpp"

namespace smawave::reference {

namespace {

struct Pt {
  double x, y;
};

double cross(const Pt& o, const Pt& a, const Pt& p) {
  return (a.x - o.x) * (p.y - o.y) - (a.y - o.y) * (p.x - o.x);
}
double cross_scale(const Pt& o, const Pt& a, const Pt& p) {
  return std::abs(a.x - o.x) * std::abs(p.y - o.y) + std::abs(a.y - o.y) * std::abs(p.x - o.x);
}

// Root of an increasing function: bracket expansion, then Illinois iterations.
template <class F>
double solve_increasing(F&& f, double lo, double hi, double width) {
  if (!(width > 0.0)) width = 1e-6;
  double flo = f(lo), fhi = f(hi);
  for (int k = 0; flo > 0.0; ++k) {
    if (k > 200) throw InternalError("riemann: no bracket below");
    hi = lo; fhi = flo;
    lo -= width; width *= 2.0; flo = f(lo);
  }
  for (int k = 0; fhi < 0.0; ++k) {
    if (k > 200) throw InternalError("riemann: no bracket above");
    lo = hi; flo = fhi;
    hi += width; width *= 2.0; fhi = f(hi);
  }
  if (flo == 0.0) return lo;
  if (fhi == 0.0) return hi;
  // Illinois (modified regula falsi): superlinear on the piecewise-smooth wave curves, and the
  // bracket is kept, so it cannot fail. Stops at |f| below 1e-14 of the bracket's values.
  const double ftol = 1e-14 * std::max(-flo, fhi);
  int side = 0;
  for (int it = 0; it < 200; ++it) {
    double m = hi - fhi * (hi - lo) / (fhi - flo);
    if (!(m > lo && m < hi)) m = 0.5 * (lo + hi);
    if (m <= lo || m >= hi) break;
    const double fm = f(m);
    if (std::abs(fm) <= ftol) return m;
    if (fm < 0.0) {
      lo = m; flo = fm;
      if (side < 0) fhi *= 0.5;
      side = -1;
    } else {
      hi = m; fhi = fm;
      if (side > 0) flo *= 0.5;
      side = 1;
    }
  }
  return 0.5 * (lo + hi);
}

// Stage of the polygon segments spanned by (lo, hi) and whether the chord follows the curve.
void classify(const Curve& c, double lo, double hi, Stage& st, bool& follows) {
  std::size_t first = c.segment(lo);
  std::size_t last = c.segment(hi);
  if (last > first && hi <= c.eps[last]) --last;
  st = c.stage[first];
  for (std::size_t k = first + 1; k <= last; ++k)
    if (c.stage[k] != st) st = Stage::mixed;
  follows = true;
  const double slo = c.sigma_at(lo), shi = c.sigma_at(hi);
  const double slope = (shi - slo) / (hi - lo);
  for (std::size_t k = first + 1; k <= last; ++k) {
    const double chord = slo + slope * (c.eps[k] - lo);
    if (std::abs(c.sigma[k] - chord) > 1e-9 * std::abs(shi - slo)) follows = false;
  }
}

// Fronts of one family from `ahead` to `behind` (velocity of ahead given, behind's forced).
std::vector<Front> family_fronts(const Curve& c, double rho, int family, const State& ahead,
                                 const State& behind) {
  std::vector<Front> out;
  const auto path = hull_path(c, ahead.eps, behind.eps);
  if (path.size() < 2) return out;
  State a = ahead;
  for (std::size_t k = 0; k + 1 < path.size(); ++k) {
    const double e0 = path[k], e1 = path[k + 1];
    const double ds = c.sigma_at(e1) - c.sigma_at(e0), de = e1 - e0;
    const double speed = std::sqrt(ds / (rho * de));
    const double dv = std::copysign(std::sqrt(ds * de / rho), de);
    State b{e1, k + 2 == path.size() ? behind.v : (family < 0 ? a.v + dv : a.v - dv)};
    if (k + 2 == path.size()) b.eps = behind.eps;
    Front f;
    f.family = family;
    f.speed = family * speed;
    if (family < 0) { f.left = a; f.right = b; } else { f.left = b; f.right = a; }
    classify(c, std::min(e0, e1), std::max(e0, e1), f.stage, f.follows_curve);
    out.push_back(f);
    a = b;
  }
  if (family > 0) std::reverse(out.begin(), out.end());
  return out;
}

// A strain scale for the first bracket of the middle state: velocity jump over the local
// tangent speed (the bracket grows by doubling if it is too small).
double bracket_width(const Curve& c, double rho, double e0, double e1, double dv) {
  const double s = std::sqrt(std::max(c.tangent(c.segment(e0)), c.tangent(c.segment(e1))) / rho);
  return std::max(1e-9, std::abs(dv) / std::max(s, 1.0));
}

// Middle state next to a boundary condition bc, the waves running from the interior state s:
// v = s.v + dir W(s.eps, eps), dir = +1 at the right end (family -1), -1 at the left end.
State boundary_middle(const Curve& c, double rho, const State& s, const Side& bc, double dir) {
  if (bc.kind == Side::Kind::traction) {
    const double em = c.eps_at(bc.value);
    return {em, s.v + dir * velocity_integral(c, rho, s.eps, em)};
  }
  const double target = dir * (bc.value - s.v);  // W(s.eps, em) must equal this
  const double em = solve_increasing(
      [&](double e) { return velocity_integral(c, rho, s.eps, e) - target; }, s.eps, s.eps,
      bracket_width(c, rho, s.eps, s.eps, target));
  return {em, bc.value};
}

}  // namespace

std::vector<double> hull_path(const Curve& c, double ahead, double behind) {
  if (ahead == behind) return {ahead};
  const double lo = std::min(ahead, behind), hi = std::max(ahead, behind);
  std::vector<Pt> pts;
  pts.push_back({lo, c.sigma_at(lo)});
  const auto b = std::upper_bound(c.eps.begin(), c.eps.end(), lo);
  for (auto it = b; it != c.eps.end() && *it < hi; ++it)
    pts.push_back({*it, c.sigma[static_cast<std::size_t>(it - c.eps.begin())]});
  pts.push_back({hi, c.sigma_at(hi)});
  const bool upper = behind > ahead;  // loading: upper concave hull
  std::vector<Pt> h;
  h.reserve(pts.size());
  for (const auto& p : pts) {
    while (h.size() >= 2) {
      const Pt& o = h[h.size() - 2];
      const Pt& a = h.back();
      const double cr = cross(o, a, p), tol = 1e-12 * cross_scale(o, a, p);
      if (upper ? cr >= -tol : cr <= tol) h.pop_back(); else break;
    }
    h.push_back(p);
  }
  std::vector<double> out;
  out.reserve(h.size());
  for (const auto& p : h) out.push_back(p.x);
  if (!upper) std::reverse(out.begin(), out.end());
  out.front() = ahead;
  out.back() = behind;
  return out;
}

double velocity_integral(const Curve& c, double rho, double ahead, double behind) {
  {
    // Fast path: no polygon vertex strictly between the two strains (one edge).
    const double lo = std::min(ahead, behind), hi = std::max(ahead, behind);
    const auto it = std::upper_bound(c.eps.begin(), c.eps.end(), lo);
    if (it == c.eps.end() || !(*it < hi)) {
      const double w = std::sqrt((c.sigma_at(hi) - c.sigma_at(lo)) * (hi - lo) / rho);
      return behind >= ahead ? w : -w;
    }
  }
  const auto path = hull_path(c, ahead, behind);
  double w = 0.0;
  for (std::size_t k = 0; k + 1 < path.size(); ++k) {
    const double ds = c.sigma_at(path[k + 1]) - c.sigma_at(path[k]);
    const double de = path[k + 1] - path[k];
    w += std::sqrt(ds * de / rho);
  }
  return behind >= ahead ? w : -w;
}

State RiemannSolution::sample(double xi) const {
  for (const auto& f : fronts)
    if (xi < f.speed) return f.left;
  return fronts.empty() ? middle : fronts.back().right;
}

RiemannSolution riemann_exact(const Curve& c, double rho, const Side& left, const Side& right) {
  using K = Side::Kind;
  if (left.kind != K::state && right.kind != K::state)
    throw InternalError("riemann_exact: both sides are boundary conditions");
  RiemannSolution sol;
  auto W = [&](double a, double b) { return velocity_integral(c, rho, a, b); };
  if (left.kind == K::state && right.kind == K::state) {
    const State l = left.state, r = right.state;
    const double lo = std::min(l.eps, r.eps), hi = std::max(l.eps, r.eps);
    const double w = bracket_width(c, rho, l.eps, r.eps, r.v - l.v);
    const double em = solve_increasing(
        [&](double e) { return l.v + W(l.eps, e) + W(r.eps, e) - r.v; }, lo, hi, w);
    sol.left = l;
    sol.right = r;
    sol.middle = {em, l.v + W(l.eps, em)};
  } else if (right.kind == K::state) {  // left boundary: family +1 only
    sol.right = right.state;
    sol.middle = boundary_middle(c, rho, right.state, left, -1.0);
    sol.left = sol.middle;
  } else {  // right boundary: family -1 only
    sol.left = left.state;
    sol.middle = boundary_middle(c, rho, left.state, right, +1.0);
    sol.right = sol.middle;
  }
  if (!std::isfinite(sol.middle.eps) || !std::isfinite(sol.middle.v))
    throw SolverError("reference", "riemann_exact", 0, "non-finite middle state", 0.0);
  auto f1 = family_fronts(c, rho, -1, sol.left, sol.middle);
  auto f2 = family_fronts(c, rho, +1, sol.right, sol.middle);
  sol.fronts = std::move(f1);
  sol.fronts.insert(sol.fronts.end(), f2.begin(), f2.end());
  return sol;
}

RiemannSolution riemann_acoustic(const Curve& c, double rho, const Side& left,
                                 const Side& right) {
  using K = Side::Kind;
  const State ref = left.kind == K::state ? left.state : right.state;
  const double E = c.tangent(c.segment(ref.eps));
  const double a = std::sqrt(E / rho);
  RiemannSolution sol;
  if (left.kind == K::state && right.kind == K::state) {
    const State l = left.state, r = right.state;
    const double em = (r.v - l.v + a * (l.eps + r.eps)) / (2.0 * a);
    sol = {l, {em, l.v + a * (em - l.eps)}, r, {}};
  } else if (right.kind == K::state) {
    const State r = right.state;
    const double em = left.kind == K::traction ? left.value / E : r.eps + (r.v - left.value) / a;
    sol.middle = {em, r.v - a * (em - r.eps)};
    sol.left = sol.middle;
    sol.right = r;
  } else {
    const State l = left.state;
    const double em = right.kind == K::traction ? right.value / E : l.eps + (right.value - l.v) / a;
    sol.middle = {em, l.v + a * (em - l.eps)};
    sol.left = l;
    sol.right = sol.middle;
  }
  auto push = [&](int fam, const State& L, const State& R) {
    if (L.eps == R.eps && L.v == R.v) return;
    Front f;
    f.family = fam;
    f.speed = fam * a;
    f.left = L;
    f.right = R;
    f.stage = c.stage[c.segment(ref.eps)];
    sol.fronts.push_back(f);
  };
  push(-1, sol.left, sol.middle);
  push(+1, sol.middle, sol.right);
  return sol;
}

}  // namespace smawave::reference
