// The MOL steppers by name (see steppers.hpp); each family is in its own file.
#include <algorithm>
#include <cmath>

#include "smawave/core/error.hpp"
#include "stepper_base.hpp"

namespace smawave::mol {

long step_budget(const RodSystem& sys) {
  const long set = sys.scene().solver.mol_max_steps;
  if (set > 0) return set;
  double n = std::ceil(sys.scene().output.end_time / sys.stable_step());
  // The fixed-step integrators take n / C_ssp steps unless the moduli grow (split up to
  // n rod.cfl / mol_split_cfl while cells flow); the error-controlled ones legitimately take
  // 10-30 n at tight tolerances on a step load (docs/perf/mol.md).
  const auto& integ = sys.scene().solver.mol_integrator;
  const double split_cfl = sys.scene().solver.mol_split_cfl;
  if (integ == "split" && split_cfl > 0.0 && split_cfl < sys.cfl()) n *= sys.cfl() / split_cfl;
  const double factor = integ == "ssp" || integ == "split" || integ == "local" ? 20.0 : 100.0;
  return std::max(5000L, static_cast<long>(factor * n));
}

std::unique_ptr<Stepper> make_stepper(const std::string& name, RodSystem& sys, SUNContext ctx,
                                      N_Vector y0) {
  if (name == "erk") return make_erk(sys, ctx, y0);
  if (name == "imex") return make_imex(sys, ctx, y0);
  if (name == "mri") return make_mri(sys, ctx, y0);
  if (name == "bdf") return make_bdf(sys, ctx, y0);
  if (name == "ssp") return make_fixed_step(sys, ctx, y0, Mode::ssp);
  if (name == "split") return make_fixed_step(sys, ctx, y0, Mode::split);
  if (name == "local") return make_fixed_step(sys, ctx, y0, Mode::local);
  // solver.mol_integrator is checked at load against mol_integrator_names().
  throw InternalError("make_stepper: no MOL integrator named '" + name + "' (mol_integrator_names() and this list differ)");
}
}  // namespace smawave::mol
