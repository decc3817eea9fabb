// MOL rod on the NiTi model: the paper's Fig. 10 scene (three-wave structure, the transformation
// front overtaken at about 0.3 ms), the splitting the solver relies on, the layout of the ODE
// system, and a stiff scene (Z1, Z2 100 times smaller) that explicit integration cannot afford.
#define BOOST_TEST_MODULE mol_niti
#include <boost/test/unit_test.hpp>

#include "../front_line.hpp"

#include <cmath>
#include <vector>
#include <cstdlib>
#include <random>

#include "smawave/core/error.hpp"
#include "smawave/material/model.hpp"
#include "smawave/rod/mol.hpp"

using namespace smawave;

namespace {

// Fig. 10: 500 MPa for 0.075 ms, then 1000 MPa (tension, Table 2 thresholds at the reference
// rate as cases/fig10_three_wave.toml), 0.3 ms.
Scene fig10(int cells, const std::string& integ) {
  Scene s;
  s.name = "fig10";
  s.material = preset("niti-tension");
  s.physics.rate_dependence = false;
  s.rod.cells = cells;
  s.loading.history = History({0.0, 0.075e-3}, {500e6, 1000e6}, false);
  s.solver.rod = RodSolver::mol;
  s.solver.mol_integrator = parse_name<MolIntegrator>(integ);
  s.solver.rtol = 1e-4;
  s.output.end_time = 0.3e-3;
  s.output.profile_times = {0.15e-3, 0.3e-3};
  s.output.plots = false;
  return s;
}

// First x (from the fixed end) where row it of the x-t field reaches `level`.
double front(const XTField& xt, std::size_t it, double level) {
  const std::size_t nx = xt.x.size();
  for (std::size_t i = 1; i < nx; ++i)
    if (xt.at(it, i - 1) < level && xt.at(it, i) >= level) {
      const double w = (level - xt.at(it, i - 1)) / (xt.at(it, i) - xt.at(it, i - 1));
      return xt.x[i - 1] + w * (xt.x[i] - xt.x[i - 1]);
    }
  return std::nan("");
}

// Line through the `level` crossings with t in [t0, t1] (the same measurement as
// tests/rod/mpm/test_mpm_fig10.cpp, so the two rods compare).
using smawave::test::Line;
Line fit_front(const XTField& xt, double level, double t0, double t1) {
  std::vector<double> ts, xs;
  for (std::size_t k = 0; k < xt.t.size(); ++k) {
    const double t = xt.t[k];
    const double x = front(xt, k, level);
    if (t < t0 || t > t1 || !std::isfinite(x)) continue;
    ts.push_back(t);
    xs.push_back(x);
  }
  return smawave::test::fit_front_line(ts, xs);
}

std::size_t row_at(const XTField& xt, double t) {
  std::size_t best = 0;
  for (std::size_t k = 0; k < xt.t.size(); ++k)
    if (std::abs(xt.t[k] - t) < std::abs(xt.t[best] - t)) best = k;
  return best;
}

}  // namespace

BOOST_AUTO_TEST_CASE(relaxation_split_is_strain_rate_free_under_the_nominal_rate) {
  // The imex/mri splitting puts sigma_t = E(n) D in the wave part and evaluates the relaxation
  // at D = 0: exact when rates(y, D) - rates(y, 0) = E(n) D e_sigma (RateSource::nominal).
  const MaterialParams p = preset("niti-tension");
  const Model1D m(p, Physics{});
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int k = 0; k < 200; ++k) {
    State1D y{1.2e9 * (u(rng) - 0.3), 0.05 * u(rng), 2e6 * (u(rng) - 0.5), 0.02 * u(rng),
              2e6 * (u(rng) - 0.5), 2e8 * u(rng)};
    const double D = 3000.0 * (u(rng) - 0.5);
    State1D a, b;
    m.rates(y, D, a);
    m.rates(y, 0.0, b);
    const auto av = a.pack(), bv = b.pack();
    BOOST_TEST(std::abs(av[0] - bv[0] - m.modulus(y) * D) <= 1e-9 * (std::abs(av[0]) + 1.0));
    for (int i = 1; i < 6; ++i) BOOST_TEST(av[i] == bv[i]);
  }
}

BOOST_AUTO_TEST_CASE(active_flows_set_the_unknowns_per_cell) {
  Scene s = fig10(20, "imex");
  s.output.end_time = 2e-6;
  s.output.profile_times = {};
  BOOST_TEST(run_mol(s).stats.at("unknowns_per_cell") == 8.0);  // sigma, 2 + 3 internal, v, eps
  s.physics.plasticity = false;
  BOOST_TEST(run_mol(s).stats.at("unknowns_per_cell") == 5.0);
  s.physics.transformation = false;
  s.physics.plasticity = true;
  BOOST_TEST(run_mol(s).stats.at("unknowns_per_cell") == 6.0);
}

BOOST_AUTO_TEST_CASE(fig10_transformation_front_is_overtaken) {
  Scene s = fig10(200, "imex");
  if (const char* c = std::getenv("SMAWAVE_MOL_FIG10_CELLS")) s.rod.cells = std::atoi(c);
  const RodResult r = run_mol(s);
  BOOST_TEST(r.method == "imex/muscl-vanleer");  // limiter auto: van Leer once a flow is on
  const XTField& xt = r.xt;
  const double sig_s = s.material.sigma_s0_tr;  // 380 MPa: the elastic precursor's level
  // At 0.15 ms: the elastic precursor (half of sigma_s) ahead of the transformation front
  // (midway between sigma_s and 500 MPa), both ahead of the wave from the 1000 MPa step.
  const std::size_t k15 = row_at(xt, 0.15e-3);
  const double xe = front(xt, k15, 0.5 * sig_s);
  const double xtr = front(xt, k15, 0.5 * (sig_s + 500e6));
  const double x2 = front(xt, k15, 750e6);
  BOOST_TEST_MESSAGE("0.15 ms: elastic front " << xe << " m, transformation front " << xtr
                                               << " m, second wave " << x2 << " m");
  BOOST_TEST(xe < xtr - 0.1);
  BOOST_TEST(xtr < x2);
  // Speeds between 0.03 and 0.07 ms (before the 1000 MPa step's waves arrive).
  const std::size_t ka = row_at(xt, 0.03e-3), kb = row_at(xt, 0.07e-3);
  const double ce = (front(xt, ka, 0.5 * sig_s) - front(xt, kb, 0.5 * sig_s)) / (xt.t[kb] - xt.t[ka]);
  const double ct = (front(xt, ka, 0.5 * (sig_s + 500e6)) - front(xt, kb, 0.5 * (sig_s + 500e6))) /
                    (xt.t[kb] - xt.t[ka]);
  BOOST_TEST_MESSAGE("elastic front " << ce << " m/s, transformation front " << ct << " m/s");
  BOOST_TEST(std::abs(ce / std::sqrt(s.material.E_A / s.rod.density) - 1.0) < 0.03);
  BOOST_TEST(ct > 400.0);
  BOOST_TEST(ct < 1200.0);
  // Overtaking: the first time the 500 MPa plateau between the transformation front and the
  // second wave is gone (gap below two cells).
  const double dx = s.rod.length / s.rod.cells;
  double t_over = std::nan("");
  for (std::size_t k = row_at(xt, 0.08e-3); k < xt.t.size(); ++k) {
    const double a = front(xt, k, 0.5 * (sig_s + 500e6)), b = front(xt, k, 750e6);
    if (std::isfinite(a) && std::isfinite(b) && b - a < 2.0 * dx) { t_over = xt.t[k]; break; }
  }
  BOOST_TEST_MESSAGE("transformation front overtaken (plateau gone) at t = " << t_over * 1e3 << " ms");
  BOOST_TEST(std::isfinite(t_over));
  BOOST_TEST(t_over > 0.2e-3);
  BOOST_TEST(t_over < 0.4e-3);
  // Where the fitted lines of the transformation front and the second wave meet (as the MPM
  // test measures it; MPM converges to about 0.29 ms, tests/rod/mpm/test_mpm_fig10.cpp).
  const Line tr = fit_front(xt, 0.5 * (sig_s + 500e6), 0.1e-3, s.output.end_time);
  const Line sw = fit_front(xt, 0.5 * (500e6 + 860e6), 0.1e-3, s.output.end_time);
  BOOST_REQUIRE(tr.n > 10 && sw.n > 10);
  const double t_meet = (sw.x0 - tr.x0) / (sw.speed - tr.speed);
  BOOST_TEST_MESSAGE("fitted: transformation " << tr.speed << " m/s, second wave " << sw.speed
                                               << " m/s, lines meet at " << t_meet * 1e3 << " ms");
  BOOST_TEST(std::abs(t_meet / 0.29e-3 - 1.0) < 0.1);
  // Energy audit: work = kinetic + stored + dissipated + hypoelastic, up to the scheme's
  // numerical dissipation at the fronts.
  const EnergyRecord& e = r.energy.back();
  BOOST_TEST_MESSAGE("energy balance error " << e.balance_error);
  BOOST_TEST(e.dissipated > 0.0);
  BOOST_TEST(std::abs(e.balance_error) < 0.05);
  // The implicit stages were solved cell by cell (cell_newton.hpp), not by the block linear solve.
  BOOST_TEST(r.stats.at("cell_newton_cells") > 0.0);
  BOOST_TEST(r.stats.at("block_setups") == 0.0);
  BOOST_TEST(r.stats.at("rhs_implicit") > 0.0);
}

BOOST_AUTO_TEST_CASE(stiff_scene_needs_an_implicit_integrator) {
  auto stiff = [](const std::string& integ) {
    Scene s = fig10(50, integ);
    s.material.Z1 /= 100.0;
    s.material.Z2 /= 100.0;
    s.rod.length = 0.2;
    s.loading.history = History({0.0}, {800e6}, false);
    s.solver.rtol = 1e-5;
    s.output.end_time = 0.02e-3;
    s.output.profile_times = {0.02e-3};
    return s;
  };
  const RodResult imex = run_mol(stiff("imex"));
  const RodResult bdf = run_mol(stiff("bdf"));
  const double n_imex = imex.stats.at("steps"), n_bdf = bdf.stats.at("steps");
  BOOST_TEST_MESSAGE("stiff scene: imex " << n_imex << " steps, bdf " << n_bdf << " steps");
  // Both implicit runs see the same front.
  const double si = imex.profiles[0].stress[25], sb = bdf.profiles[0].stress[25];
  BOOST_TEST(std::abs(si - sb) < 0.02 * 800e6);
  Scene e = stiff("erk");
  e.solver.mol_max_steps = static_cast<long>(20 * n_imex);
  try {
    const RodResult erk = run_mol(e);
    BOOST_TEST_MESSAGE("erk finished in " << erk.stats.at("steps") << " steps");
    BOOST_TEST(erk.stats.at("steps") > 5.0 * n_imex);
  } catch (const SolverError& err) {
    BOOST_TEST_MESSAGE("erk: " << err.what());
    // Either the step budget runs out or an unstable step overflows the right-hand side.
    BOOST_TEST((err.flag_name() == "ARK_TOO_MUCH_WORK" || err.flag_name() == "ARK_UNREC_RHSFUNC_ERR"));
    BOOST_TEST(std::string(err.what()).find("stiff") != std::string::npos);
  }
}

BOOST_AUTO_TEST_CASE(strong_compression_precursor_sits_at_the_transformation_start) {
  // cases/fig15_compression.toml at 200 cells: -1700 MPa on the compression material (Table 3,
  // rate-dependent thresholds at 1000 1/s). The elastic precursor runs ahead of one composite
  // shock and must carry sigma_s (the overstress relaxes toward it, never below). With the MC
  // limiter the MUSCL rod put the precursor at -360 MPa instead of -505 at every resolution
  // (200 to 2000 cells), and the composite 3.6% fast; van Leer and minmod do not
  // (docs/mol.md, "Limiter").
  auto scene = [](const std::string& lim) {
    Scene s;
    s.name = "fig15_compression";
    s.material = preset("niti-compression");
    s.material.nominal_strain_rate = 1000.0;
    s.rod.cells = 200;
    s.loading.history = History({0.0}, {-1700e6}, false);
    s.solver.rod = RodSolver::mol;
    s.solver.mol_integrator = MolIntegrator::bdf;
    s.solver.mol_limiter = parse_name<MolLimiter>(lim);
    s.solver.rtol = 1e-5;
    s.output.end_time = 0.15e-3;
    s.output.profile_times = {0.15e-3};
    s.output.plots = false;
    return s;
  };
  const Scene probe = scene("vanleer");
  const double sigma_s = Model1D(probe.material, probe.physics).thresholds(1000.0).sigma_s;
  for (const std::string lim : {"vanleer", "minmod", "mc"}) {
    const RodResult r = run_mol(scene(lim));
    const Profile& p = r.profiles.back();
    // The plateau between the precursor (~0.64 m at 0.15 ms) and the shock (~0.79 m): x = 0.70 m.
    std::size_t i = 0;
    while (i + 1 < p.x.size() && p.x[i] < 0.70) ++i;
    BOOST_TEST_MESSAGE(lim << ": stress at x = 0.70 m, t = 0.15 ms: " << p.stress[i] / 1e6 << " MPa (sigma_s "
                           << sigma_s / 1e6 << " MPa)");
    if (lim != "mc") BOOST_TEST(std::abs(std::abs(p.stress[i]) - sigma_s) < 0.02 * sigma_s, lim);
  }
}
