// The CFL-controlled SSP integrators of the MOL rod (issue [mol-speed]): the Butcher tables,
// the step count and sharpness on the elastic step, the stiff transformation scene against its
// exact waves, the step budget, and the inputs the split integrator refuses.
#define BOOST_TEST_MODULE mol_ssp
#include <boost/test/data/test_case.hpp>
#include <boost/test/unit_test.hpp>

#include <cmath>

#include "mol_test_util.hpp"
#include "smawave/core/error.hpp"
#include "smawave/material/params.hpp"
#include "smawave/rod/mol.hpp"
#include "ssp.hpp"

using namespace smawave;
using namespace smawave::moltest;
namespace bdata = boost::unit_test::data;

BOOST_DATA_TEST_CASE(ssp_tables_satisfy_their_order_conditions, bdata::make({"ssprk33", "ssprk104"}), name) {
  const mol::SspTable t = mol::ssp_table(name);
  const int s = t.stages;
  auto A = [&](int i, int j) { return t.A[i * s + j]; };
  std::vector<double> Ac(s, 0.0), Ac2(s, 0.0), AAc(s, 0.0);
  for (int i = 0; i < s; ++i) {
    for (int j = 0; j < s; ++j) {
      if (j >= i) BOOST_TEST(A(i, j) == 0.0);  // explicit
      Ac[i] += A(i, j) * t.c[j];
      Ac2[i] += A(i, j) * t.c[j] * t.c[j];
    }
  }
  for (int i = 0; i < s; ++i)
    for (int j = 0; j < s; ++j) AAc[i] += A(i, j) * Ac[j];
  double b1 = 0, bc = 0, bc2 = 0, bAc = 0, bc3 = 0, bcAc = 0, bAc2 = 0, bAAc = 0;
  for (int i = 0; i < s; ++i) {
    b1 += t.b[i];
    bc += t.b[i] * t.c[i];
    bc2 += t.b[i] * t.c[i] * t.c[i];
    bAc += t.b[i] * Ac[i];
    bc3 += t.b[i] * std::pow(t.c[i], 3);
    bcAc += t.b[i] * t.c[i] * Ac[i];
    bAc2 += t.b[i] * Ac2[i];
    bAAc += t.b[i] * AAc[i];
  }
  const double tol = 1e-13;
  BOOST_TEST(std::abs(b1 - 1.0) < tol);
  BOOST_TEST(std::abs(bc - 0.5) < tol);
  BOOST_TEST(std::abs(bc2 - 1.0 / 3) < tol);
  BOOST_TEST(std::abs(bAc - 1.0 / 6) < tol);
  if (t.order >= 4) {
    BOOST_TEST(std::abs(bc3 - 0.25) < tol);
    BOOST_TEST(std::abs(bcAc - 0.125) < tol);
    BOOST_TEST(std::abs(bAc2 - 1.0 / 12) < tol);
    BOOST_TEST(std::abs(bAAc - 1.0 / 24) < tol);
  } else {  // SSPRK(3,3) is exactly third order: b A A c = 0, not 1/24
    BOOST_TEST(std::abs(bAAc - 1.0 / 24) > 1e-3);
  }
  // Every stage value is a convex combination of forward-Euler steps of size h / C at most:
  // no coefficient exceeds 1 / C (both tables have non-negative coefficients).
  for (double a : t.A) BOOST_TEST((a >= 0.0 && a <= 1.0 / t.ssp_coefficient + 1e-15));
}

namespace {
// L1 error of a stress profile against the exact cell averages of the elastic step (S from the
// loaded end, doubled by the reflection at the fixed end), over L x 2S as in issue [mol-speed].
double step_error(const Profile& p, double S) {
  const double c = kC(), L = 1.0, dx = p.x[1] - p.x[0];
  double e = 0.0;
  for (std::size_t i = 0; i < p.x.size(); ++i) {
    double avg = 0.0;
    const int M = 64;
    for (int k = 0; k < M; ++k) {
      const double x = p.x[i] + dx * ((k + 0.5) / M - 0.5);
      avg += (x > L - c * p.t ? S : 0.0) + (c * p.t > L && x < c * p.t - L ? S : 0.0);
    }
    e += std::abs(p.stress[i] - avg / M) * dx;
  }
  return e / (L * 2.0 * S);
}
}  // namespace

BOOST_AUTO_TEST_CASE(elastic_step_is_sharp_at_the_cfl_step_count) {
  // cases/verify_elastic.toml at 2000 cells with the defaults (local = ssp on an elastic scene,
  // SSPRK(10,4) at 6 x rod.cfl, the auto limiter = superbee on an elastic scene).
  Scene s = elastic_scene(2000, "local");
  s.output.end_time = 0.45e-3;
  s.output.profile_times = {0.2e-3, 0.45e-3};
  s.output.gauges = {0.75, 0.5};
  const RodResult r = run_mol(s);
  const double h_cfl = 6.0 * s.rod.cfl * (1.0 / 2000) / kC();
  const double n_cfl = s.output.end_time / h_cfl;
  BOOST_TEST_MESSAGE("steps " << r.stats.at("steps") << ", CFL count " << n_cfl);
  BOOST_TEST(r.stats.at("steps") >= n_cfl - 1.0);
  BOOST_TEST(r.stats.at("steps") <= 1.5 * n_cfl);
  BOOST_TEST(r.stats.at("rhs_explicit") <= 10.0 * r.stats.at("steps") + 1.0);
  const double e1 = step_error(r.profiles[0], 100e6), e2 = step_error(r.profiles[1], 100e6);
  BOOST_TEST_MESSAGE("L1 error " << e1 << " at 0.2 ms, " << e2 << " at 0.45 ms");
  BOOST_TEST(e1 < 6e-4);
  BOOST_TEST(e2 < 7e-4);
  // van Leer everywhere is the less sharp scheme (1.2e-3 and 1.5e-3 measured).
  s.solver.mol_limiter = MolLimiter::vanleer;
  const RodResult v = run_mol(s);
  BOOST_TEST(step_error(v.profiles[0], 100e6) > 1.5 * e1);
}


BOOST_AUTO_TEST_CASE(stiff_transformation_costs_what_table2_stiffness_costs) {
  // Exact waves (rate-independent limit): precursor sqrt(E / rho) = 3162.3 m/s carrying 300 MPa,
  // composite shock 300 -> 700 MPa at 1195.2 m/s (front tracking, cases/stiff_transformation.toml).
  const RodResult st = run_mol(stiff_transformation(400, 0.01e6));
  const RodResult t2 = run_mol(stiff_transformation(400, 10e6));
  BOOST_TEST(st.method == "local/muscl-vanleer");
  // The step is the CFL step whatever the stiffness; the relaxed cells are of the same number.
  BOOST_TEST(st.stats.at("steps") == t2.stats.at("steps"));
  BOOST_TEST_MESSAGE("relaxed cell-stages: Z1 = 0.01 MPa " << st.stats.at("relax_cells") << ", 10 MPa "
                                                          << t2.stats.at("relax_cells"));
  BOOST_TEST(st.stats.at("relax_cells") < 3.0 * t2.stats.at("relax_cells"));
  // SSPRK(10,4) has the stage times c = 1/3, 1/2, 2/3 twice: their second stage value reuses
  // the first one's return map (FixedStep::relax_stage); SSPRK(3,3) (c = 0, 1, 1/2) has none.
  BOOST_TEST(st.stats.at("relax_reused") > 0.2 * st.stats.at("relax_cells"));
  Scene s33 = stiff_transformation(100, 10e6);
  s33.solver.mol_ssp = MolSsp::ssprk33;
  const RodResult r33 = run_mol(s33);
  BOOST_TEST(r33.stats.at("relax_cells") > 0.0);
  BOOST_TEST(r33.stats.at("relax_reused") == 0.0);
  const Profile& p = st.profiles.at(0);
  auto first_above = [&](double level) {  // from the fixed end
    for (std::size_t i = 1; i < p.x.size(); ++i)
      if (p.stress[i - 1] < level && p.stress[i] >= level)
        return p.x[i - 1] + (level - p.stress[i - 1]) / (p.stress[i] - p.stress[i - 1]) * (p.x[i] - p.x[i - 1]);
    return std::nan("");
  };
  const double t = 0.2e-3;
  const double c_pre = (1.0 - first_above(150e6)) / t, c_comp = (1.0 - first_above(500e6)) / t;
  BOOST_TEST_MESSAGE("precursor " << c_pre << " m/s (3162.3), composite " << c_comp << " m/s (1195.2)");
  BOOST_TEST(std::abs(c_pre / 3162.3 - 1.0) < 0.02);
  BOOST_TEST(std::abs(c_comp / 1195.2 - 1.0) < 0.02);
  // The plateau between them sits at sigma_s = 300 MPa.
  std::size_t i = 0;
  while (i + 1 < p.x.size() && p.x[i] < 1.0 - 0.5 * (c_pre + c_comp) * t) ++i;
  BOOST_TEST(std::abs(p.stress[i] / 300e6 - 1.0) < 0.02);
}

BOOST_AUTO_TEST_CASE(an_exhausted_step_budget_is_a_solver_error_with_statistics) {
  Scene s = stiff_transformation(100, 0.01e6);
  s.solver.mol_max_steps = 10;
  try {
    run_mol(s);
    BOOST_FAIL("the budget of 10 steps should not suffice");
  } catch (const SolverError& e) {
    BOOST_TEST(e.flag_name() == "ARK_TOO_MUCH_WORK");
    const std::string what = e.what();
    BOOST_TEST(what.find("exhausted after 10 steps") != std::string::npos, what);
    BOOST_TEST(what.find("relax_cells") != std::string::npos, what);
  }
}

// split with material.rate_source = "local" is refused at load: see tests/io/test_case.cpp,
// rod_solver_options_are_checked_at_load.

BOOST_AUTO_TEST_CASE(split_says_its_fronts_run_fast_on_flowing_material) {
  // docs/mol.md, "split on flowing material": one line naming the reason and the remedies, when
  // solver.mol_split_cfl does not limit the step.
  auto split_note = [](const RodResult& r) {
    for (const auto& n : r.notes)
      if (n.rfind("split:", 0) == 0) return n;
    return std::string{};
  };
  Scene s = stiff_transformation(100, 10e6);
  s.solver.mol_integrator = MolIntegrator::split;
  s.solver.mol_split_cfl = 0.0;
  const std::string n = split_note(run_mol(s));
  BOOST_TEST(n.find("run fast") != std::string::npos, n);
  BOOST_TEST(n.find("\"local\"") != std::string::npos, n);
  BOOST_TEST(n.find("mol_split_cfl") != std::string::npos, n);
  BOOST_TEST(n.find('\n') == std::string::npos, n);
  s.solver.mol_split_cfl = 0.1;  // the default
  BOOST_TEST(split_note(run_mol(s)).empty());
  s.solver.mol_split_cfl = 0.0;
  s.rod.cfl = 0.05;  // SSPRK(10,4)'s step C rod.cfl = 0.3 dx / c: still above the accurate 0.1
  BOOST_TEST(!split_note(run_mol(s)).empty());
  s.rod.cfl = 0.01;  // 0.06 dx / c: a step short enough without the limit, so no note
  BOOST_TEST(split_note(run_mol(s)).empty());
  s.rod.cfl = 0.5;
  s.solver.mol_integrator = MolIntegrator::local;
  BOOST_TEST(split_note(run_mol(s)).empty());
  BOOST_TEST(split_note(run_mol(elastic_scene(100, "split"))).empty());  // nothing flows
}

BOOST_AUTO_TEST_CASE(split_limits_its_step_while_cells_flow) {
  // At the CFL step split's fronts run fast on flowing material (docs/mol.md: +8.6 % on
  // cases/stiff_mol.toml); with its step limited to 0.1 dx / c_max while cells flow (the
  // default), the composite shock 381 -> 772 MPa runs at the exact 884.2 m/s within 2 %
  // (speed of the 590 MPa crossing between the two profiles).
  auto speed = [](const RodResult& r) {
    const Profile &a = r.profiles.at(0), &b = r.profiles.at(1);
    return (crossing(a, 590e6) - crossing(b, 590e6)) / (b.t - a.t);
  };
  Scene s = stiff_mol("split");
  const RodResult r = run_mol(s);
  BOOST_TEST(r.stats.at("steps_split_limited") > 0.5 * r.stats.at("steps"));
  BOOST_TEST_MESSAGE("split composite " << speed(r) << " m/s (exact 884.2)");
  BOOST_TEST(std::abs(speed(r) / 884.2 - 1.0) < 0.02);
  s.solver.mol_split_cfl = 0.0;  // the CFL step
  const RodResult r0 = run_mol(s);
  BOOST_TEST_MESSAGE("split at the CFL step " << speed(r0) << " m/s");
  BOOST_TEST(speed(r0) / 884.2 - 1.0 > 0.02);  // 906.4 m/s here; the wave table says 960.1
  BOOST_TEST(r0.stats.at("steps_split_limited") == 0.0);
  // Before anything flows the step is the SSP step: an elastic scene is never limited.
  BOOST_TEST(run_mol(elastic_scene(100, "split")).stats.at("steps_split_limited") == 0.0);
}
