#pragma once
// The four time integrators of the MOL rod behind one small interface:
//   erk   ARKODE ERKStep, explicit adaptive; the CFL limit enters through ERKStepSetStabilityFn
//   imex  ARKODE ARKStep: wave explicit, cell-local relaxation implicit (block linear solver)
//   mri   ARKODE MRIStep: wave slow (explicit, fixed step at the CFL limit), relaxation fast
//         (inner ARKStep, implicit adaptive, block linear solver)
//   bdf   CVODE BDF, Newton with SPGMR and the block-Jacobi preconditioner from the cell blocks
// Contract: reset(t, y) (re)starts at a loading breakpoint; evolve(tout, tstop, y) advances to
// tout <= tstop and returns y(tout) (dense output); failures throw SolverError (or rethrow the
// exception raised inside a callback). The total step budget is Scene.solver.mol_max_steps.
#include <map>
#include <memory>
#include <string>

#include "rod_system.hpp"
#include "sundials_util.hpp"

namespace smawave::mol {

class Stepper {
 public:
  virtual ~Stepper() = default;
  virtual void reset(double t, N_Vector y) = 0;
  virtual void evolve(double tout, double tstop, N_Vector y) = 0;
  virtual void stats(std::map<std::string, double>& out) const = 0;
};

std::unique_ptr<Stepper> make_stepper(const std::string& name, RodSystem& sys, SUNContext ctx,
                                      N_Vector y0);

}  // namespace smawave::mol
