// The cell-local Newton of imex, mri and bdf (src/rod/mol/cell_newton.hpp) on the stiff
// transformation scene: the waves against the exact ones, the step count against Table 2's
// stiffness, and elastic cells that cost no Newton iteration.
#define BOOST_TEST_MODULE mol_cell_newton
#include <boost/test/data/test_case.hpp>
#include <boost/test/unit_test.hpp>

#include <cmath>

#include "mol_test_util.hpp"
#include "smawave/rod/mol.hpp"

using namespace smawave;
using namespace smawave::moltest;
namespace bdata = boost::unit_test::data;

BOOST_DATA_TEST_CASE(stiff_transformation_is_solved_cell_by_cell, bdata::make({"imex", "mri", "bdf"}), integ) {
  Scene st = stiff_transformation(200, 0.01e6), t2 = stiff_transformation(200, 10e6);
  st.solver.mol_integrator = t2.solver.mol_integrator = parse_name<MolIntegrator>(integ);
  const RodResult rs = run_mol(st), r2 = run_mol(t2);
  BOOST_TEST(rs.method.rfind(std::string(integ) + "/", 0) == 0u, rs.method);
  BOOST_TEST(rs.stats.at("cell_newton_cells") > 0.0);
  // Z1 / 1000 costs steps, not failures: before the cell Newton imex exhausted its step budget
  // here and bdf took 46 s at 1000 cells with a composite 3 % slow; mri's inner ARKStep, with
  // MRI's forcing in its implicit part and SUNDIALS' Newton, did not finish in 15 min at 1000
  // cells (docs/perf/mol.md). mri's slow step is the fixed CFL step: its inner steps are compared.
  const std::string steps = std::string(integ) == "mri" ? "fast_steps" : "steps";
  BOOST_TEST_MESSAGE(integ << ": " << steps << " " << rs.stats.at(steps) << " at Z1 = 0.01 MPa, "
                           << r2.stats.at(steps) << " at 10 MPa");
  BOOST_TEST(rs.stats.at(steps) < 3.0 * r2.stats.at(steps));
  const Profile& p = rs.profiles.at(0);
  const double t = 0.2e-3;
  const double c_pre = (1.0 - crossing(p, 150e6)) / t, c_comp = (1.0 - crossing(p, 500e6)) / t;
  BOOST_TEST_MESSAGE(integ << ": precursor " << c_pre << " m/s (3162.3), composite " << c_comp << " m/s (1195.2)");
  BOOST_TEST(std::abs(c_pre / 3162.3 - 1.0) < 0.02);
  BOOST_TEST(std::abs(c_comp / 1195.2 - 1.0) < 0.02);
}

BOOST_AUTO_TEST_CASE(an_elastic_cell_costs_no_newton_iteration) {
  // At 0.05 ms the composite wave has crossed 6 % of the rod: the other cells are elastic (the
  // precursor carries sigma_s, where the transformation does not flow) and are never solved.
  Scene s = stiff_transformation(200, 10e6);
  s.solver.mol_integrator = MolIntegrator::imex;
  s.output.end_time = 0.05e-3;
  s.output.profile_times = {0.05e-3};
  const RodResult r = run_mol(s);
  const double solved = r.stats.at("cell_newton_cells"), visits = r.stats.at("cell_newton_solves") * 200;
  BOOST_TEST_MESSAGE("cells solved " << solved << " of " << visits << " cell-stages");
  BOOST_TEST(solved > 0.0);
  BOOST_TEST(solved < 0.15 * visits);
  // Every Newton iteration belongs to a solved cell; most start converged from the return map.
  BOOST_TEST(r.stats.at("cell_newton_iters") >= solved);
  BOOST_TEST(r.stats.at("cell_newton_iters") < 2.0 * solved);
}
