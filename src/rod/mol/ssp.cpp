// The SSP Runge-Kutta tables of the CFL-controlled MOL integrators (see ssp.hpp).
#include "ssp.hpp"

#include "smawave/core/error.hpp"
#include "smawave/rod/registry.hpp"

namespace smawave::mol {

namespace {

// A stage or solution value u_n + h sum_k coef[k] F_k, as its coefficients on the stage
// derivatives F_k (the coefficient of u_n is one for every consistent combination).
using Combo = std::vector<double>;

Combo affine(double a, const Combo& x, double b, const Combo& y) {
  Combo r(x.size());
  for (std::size_t k = 0; k < x.size(); ++k) r[k] = a * x[k] + b * y[k];
  return r;
}

// Ketcheson's SSPRK(10,4) (SIAM J. Sci. Comput. 30, 2008, "Highly efficient strong stability
// preserving Runge-Kutta methods with low-storage implementations"), read off its two-register
// form
//   q1 = q2 = u;  5 times: q1 += h/6 F(q1);  q2 = q2/25 + 9 q1/25;  q1 = 15 q2 - 5 q1;
//   4 times: q1 += h/6 F(q1);  u_new = q2 + 3/5 q1 + h/10 F(q1)
// by running it on coefficient vectors: the stage value of stage k is the current q1.
SspTable ssprk104() {
  const int s = 10;
  SspTable t{"ssprk104", s, 4, 6.0, std::vector<double>(s * s, 0.0), {}, {}};
  Combo q1(s, 0.0), q2(s, 0.0);
  int k = 0;
  auto stage = [&](double w) {
    for (int j = 0; j < s; ++j) t.A[k * s + j] = q1[j];
    q1[k] += w;
    ++k;
  };
  for (int i = 0; i < 5; ++i) stage(1.0 / 6.0);
  // The u_n coefficients: q2 = 1/25 + 9/25 = 2/5, q1 = 15 * 2/5 - 5 = 1 (consistent).
  q2 = affine(1.0 / 25.0, q2, 9.0 / 25.0, q1);
  q1 = affine(15.0, q2, -5.0, q1);
  for (int i = 0; i < 4; ++i) stage(1.0 / 6.0);
  for (int j = 0; j < s; ++j) t.A[k * s + j] = q1[j];
  Combo last(s, 0.0);
  last[k] = 1.0 / 10.0;
  t.b = affine(1.0, q2, 3.0 / 5.0, q1);
  for (int j = 0; j < s; ++j) t.b[j] += last[j];
  return t;
}

SspTable ssprk33() {
  // Shu and Osher (1988): u1 = u + h F(u); u2 = 3/4 u + 1/4 (u1 + h F(u1));
  // u_new = 1/3 u + 2/3 (u2 + h F(u2)).
  return {"ssprk33", 3, 3, 1.0, {0, 0, 0, 1, 0, 0, 0.25, 0.25, 0}, {1.0 / 6, 1.0 / 6, 2.0 / 3}, {}};
}

// The SSP tables: {id, name, make}; "auto" resolves to one of them (resolve_ssp_table).
constexpr MolSspEntry kSsp[] = {
    {MolSsp::automatic, "auto", nullptr}, {MolSsp::ssprk104, "ssprk104", ssprk104}, {MolSsp::ssprk33, "ssprk33", ssprk33}};

}  // namespace

const std::vector<std::string>& ssp_table_names() {
  static const std::vector<std::string> n = names_where(mol_ssp_tables(), [](const auto& e) { return e.make != nullptr; });
  return n;
}

std::string resolve_ssp_table(const Scene& scene) {
  const SolverOptions& solver = scene.solver;
  if (solver.mol_ssp != MolSsp::automatic) return name_of(solver.mol_ssp);
  const bool limited = solver.mol_integrator == MolIntegrator::split && solver.mol_split_cfl > 0.0;
  return name_of(limited && !scene.physics.elastic() ? MolSsp::ssprk33 : MolSsp::ssprk104);
}

double split_cfl_limit(const Scene& scene) {
  const double limit = scene.solver.mol_split_cfl;
  if (scene.solver.mol_integrator != MolIntegrator::split || scene.physics.elastic() || !(limit > 0.0)) return 0.0;
  const double ssp_cfl = ssp_table(resolve_ssp_table(scene)).ssp_coefficient * scene.rod.cfl;
  return limit < ssp_cfl ? limit : 0.0;
}

double split_flow_cfl(const Scene& scene) {
  if (scene.solver.mol_integrator != MolIntegrator::split) return 0.0;
  const double limit = split_cfl_limit(scene);
  return limit > 0.0 ? limit : ssp_table(resolve_ssp_table(scene)).ssp_coefficient * scene.rod.cfl;
}

SspTable ssp_table(const std::string& name) {
  const MolSspEntry* e = find_entry(mol_ssp_tables(), name);
  if (!e || !e->make) throw InternalError("unknown SSP table " + name);
  SspTable t = e->make();
  t.c.assign(static_cast<std::size_t>(t.stages), 0.0);
  for (int i = 0; i < t.stages; ++i)
    for (int j = 0; j < t.stages; ++j) t.c[i] += t.A[i * t.stages + j];
  return t;
}

}  // namespace smawave::mol

namespace smawave {
std::span<const MolSspEntry> mol_ssp_tables() { return mol::kSsp; }
}  // namespace smawave
