#pragma once
// The four time integrators of the MOL rod behind one small interface:
//   erk   ARKODE ERKStep, explicit adaptive; the CFL limit enters through ERKStepSetStabilityFn
//   imex  ARKODE ARKStep (ARK4(3)7L[2]SA): wave explicit, cell-local relaxation implicit, its
//         stage solved cell by cell (CellNewton: each cell's return map, then Newton with a line
//         search and a per-cell test); under material.rate_source = "local" the relaxation
//         couples neighbours and SUNDIALS' Newton with the block linear solver is used instead
//   mri   ARKODE MRIStep: wave slow (explicit, fixed step at the CFL limit), relaxation fast
//         (inner ARKStep, implicit adaptive, block linear solver)
//   bdf   CVODE BDF; its stage solved by the nonlinear block-Jacobi iteration of CellNewton
//         (wave part at the last iterate, each cell's relaxation solved as in imex); under the
//         local rate source Newton with SPGMR and the block-Jacobi preconditioner
//   ssp   ARKODE ERKStep with an SSP Butcher table, fixed CFL step from the current moduli
//   split Strang splitting: point integrator per inelastic cell, SSP step of the wave part
// Contract: reset(t, y) (re)starts at a loading breakpoint; evolve(tout, tstop, y) advances to
// tout <= tstop and returns y(tout) (dense output); failures throw SolverError (or rethrow the
// exception raised inside a callback). The total step budget is step_budget(sys).
#include <map>
#include <memory>
#include <string>

#include "rod_system.hpp"
#include "smawave/sundials/owners.hpp"

namespace smawave::mol {

class Stepper {
 public:
  virtual ~Stepper() = default;
  virtual void reset(double t, N_Vector y) = 0;
  virtual void evolve(double tout, double tstop, N_Vector y) = 0;
  virtual void stats(std::map<std::string, double>& out) const = 0;
  // True for the fixed-step integrators (ssp, split), whose outputs between step ends are linear
  // interpolations: the caller passes the times that must be exact (profiles) as stop times.
  virtual bool interpolates() const { return false; }
  // The integrator's statistics as SUNDIALS prints them (ARKStepPrintAllStats,
  // CVodePrintAllStats, ...): a table, or CSV; "" where there is no SUNDIALS integrator.
  virtual std::string print_stats(bool csv) const = 0;
};

// solver.mol_max_steps, or (0) 20 (fixed-step) or 100 (adaptive integrators) times the CFL
// step count T / stable_step(), at least 5000.
long step_budget(const RodSystem& sys);

std::unique_ptr<Stepper> make_stepper(const std::string& name, RodSystem& sys, SUNContext ctx,
                                      N_Vector y0);

}  // namespace smawave::mol
