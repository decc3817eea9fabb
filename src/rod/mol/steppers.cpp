// The MOL steppers by name (see steppers.hpp); each family is in its own file.
#include <algorithm>
#include <cmath>

#include "smawave/core/error.hpp"
#include "smawave/rod/registry.hpp"
#include "ssp.hpp"
#include "stepper_base.hpp"

namespace smawave::mol {

long step_budget(const RodSystem& sys) {
  const long set = sys.scene().solver.mol_max_steps;
  if (set > 0) return set;
  double n = std::ceil(sys.scene().output.end_time / sys.stable_step());
  // The fixed-step integrators take n / C_ssp steps unless the moduli grow (split up to
  // n rod.cfl / mol_split_cfl while cells flow); the error-controlled ones legitimately take
  // 10-30 n at tight tolerances on a step load (docs/perf/mol.md).
  const MolIntegrator integ = sys.scene().solver.mol_integrator;
  if (const double limit = split_cfl_limit(sys.scene()); limit > 0.0 && limit < sys.cfl()) n *= sys.cfl() / limit;
  const double factor = mol_integrator_entry(integ).traits.fixed_step ? 20.0 : 100.0;
  return std::max(5000L, static_cast<long>(factor * n));
}

std::unique_ptr<Stepper> make_stepper(MolIntegrator id, RodSystem& sys, SUNContext ctx, N_Vector y0) {
  switch (id) {  // one case per entry of the registry (rod/registry.cpp); -Wswitch names a missing one
    case MolIntegrator::erk: return make_erk(sys, ctx, y0);
    case MolIntegrator::imex: return make_imex(sys, ctx, y0);
    case MolIntegrator::mri: return make_mri(sys, ctx, y0);
    case MolIntegrator::bdf: return make_bdf(sys, ctx, y0);
    case MolIntegrator::ssp: return make_fixed_step(sys, ctx, y0, Mode::ssp);
    case MolIntegrator::split: return make_fixed_step(sys, ctx, y0, Mode::split);
    case MolIntegrator::local: return make_fixed_step(sys, ctx, y0, Mode::local);
  }
  throw InternalError("make_stepper: a MOL integrator without a stepper");
}
}  // namespace smawave::mol
