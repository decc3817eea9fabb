#pragma once
// CFL-controlled strong-stability-preserving Runge-Kutta integration of the MOL rod (issue
// [mol-speed]), as PyClaw's SharpClaw does it: a fixed step chosen before every step from the
// largest characteristic speed of the current state (the tangent moduli E(n) of the cells),
//     h = C_ssp * rod.cfl * dx / c_max(y),
// where C_ssp is the SSP coefficient of the table (the multiple of the forward-Euler step that
// keeps every stage a convex combination of forward-Euler steps). The tables go to ARKODE's
// ERKStep as Butcher tables; ERKStep takes one fixed step per call (ARK_ONE_STEP).
//   ssp    everything explicit (rhs_full): cheap, but the relaxation must not be stiff
//   split  Strang splitting: half a relaxation step of every inelastic cell with the point
//          integrator (solver.point_integrator, at zero strain rate: the overstress relaxes at
//          fixed total strain), a full SSP step of the wave part, half a relaxation step.
//          Elastic cells are skipped by the point integrator's elastic trial and cost nothing.
// Outputs between step ends are linear interpolations of the two bracketing states; profile
// times are hit exactly (mol.cpp passes them as stop times, see Stepper::interpolates()).
#include <string>
#include <vector>

#include "smawave/scene/scene.hpp"

namespace smawave::mol {

// An explicit Butcher table with its SSP coefficient.
struct SspTable {
  std::string name;
  int stages = 0, order = 0;
  double ssp_coefficient = 1.0;
  std::vector<double> A, b, c;  // A row-major stages x stages (strictly lower)
};

// "ssprk33" (Shu-Osher, 3 stages, order 3, C = 1) or "ssprk104" (Ketcheson 2008, 10 stages,
// order 4, C = 6; built from its low-storage form). Throws InternalError for other names.
SspTable ssp_table(const std::string& name);
// The table solver.mol_ssp names ("auto": ssprk33 for split on an inelastic scene with its step
// limited by solver.mol_split_cfl, whose steps are too short for SSPRK(10,4)'s larger one;
// ssprk104 otherwise, split on an elastic scene too, where nothing relaxes).
std::string resolve_ssp_table(const Scene& scene);
// The Courant number c_max h / dx at which split's step is limited while cells flow
// (solver.mol_split_cfl), or 0 when nothing limits it: another integrator, an elastic scene,
// mol_split_cfl = 0, or a limit at or above the SSP step C_ssp rod.cfl.
double split_cfl_limit(const Scene& scene);
// The Courant number of split's step between two relaxations while cells flow: the limit above
// where it applies, else the SSP step C_ssp rod.cfl (0 for another integrator).
double split_flow_cfl(const Scene& scene);
const std::vector<std::string>& ssp_table_names();

}  // namespace smawave::mol
