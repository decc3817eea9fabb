// The MOL integrators' registry with its make column, and the step budget (see steppers.hpp);
// each family of steppers is in its own file.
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
  return mol_integrator_entry(id).make(sys, ctx, y0);
}
}  // namespace smawave::mol

namespace smawave {

namespace {
using P = SundialsPackage;
using mol::Mode;
using mol::RodSystem;
template <Mode M>
std::unique_ptr<mol::Stepper> make_fixed(RodSystem& sys, SUNContext ctx, N_Vector y0) {
  return mol::make_fixed_step(sys, ctx, y0, M);
}
// The MOL integrators: {id, name, {fixed_step, implicit, package, uses_point_integrator}, make}.
// Adding one is its entry here, its enum value (scene/scene.hpp) and its stepper's file.
constexpr MolIntegratorEntry kMolIntegrators[] = {
    {MolIntegrator::erk, "erk", {false, false, P::arkode, false}, mol::make_erk},
    {MolIntegrator::imex, "imex", {false, true, P::arkode, false}, mol::make_imex},
    {MolIntegrator::mri, "mri", {false, true, P::arkode, false}, mol::make_mri},
    {MolIntegrator::bdf, "bdf", {false, true, P::cvode, false}, mol::make_bdf},
    {MolIntegrator::ssp, "ssp", {true, false, P::none, false}, make_fixed<Mode::ssp>},
    {MolIntegrator::split, "split", {true, true, P::none, true}, make_fixed<Mode::split>},
    {MolIntegrator::local, "local", {true, true, P::none, true}, make_fixed<Mode::local>},
};
}  // namespace

std::span<const MolIntegratorEntry> mol_integrators() { return kMolIntegrators; }

}  // namespace smawave
