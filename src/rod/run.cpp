#include "smawave/rod/run.hpp"

#include "smawave/core/error.hpp"
#include "smawave/reference/reference.hpp"
#include "smawave/rod/mol.hpp"
#include "smawave/rod/mpm.hpp"

namespace smawave {

namespace {

RodResult run_reference_rod(const Scene& scene, FieldSink* fields) {
  if (fields)  // the case load refuses output.fields = "hdf5" for the reference (has_fields = false)
    throw InternalError("run_rod: a field sink for the exact reference, which has no cells or particles to write");
  return run_reference(scene);
}

constexpr std::string_view kMpmVariants[] = {"solver.point_integrator", "solver.mpm_update", "solver.mpm_shape",
                                             "solver.mpm_traction", "solver.mpm_strain", "solver.point_batch"};
constexpr std::string_view kMolVariants[] = {"solver.mol_integrator", "solver.mol_scheme", "solver.mol_limiter",
                                             "solver.mol_ssp", "solver.point_integrator"};
constexpr std::string_view kReferenceVariants[] = {"solver.backbone", "solver.reference_segments"};

constexpr RodSolverEntry kRodSolvers[] = {
    {RodSolver::mpm, "mpm", kMpmVariants, true, run_mpm},
    {RodSolver::mol, "mol", kMolVariants, true, run_mol},
    {RodSolver::reference, "reference", kReferenceVariants, false, run_reference_rod},
};

}  // namespace

std::span<const RodSolverEntry> rod_solvers() { return kRodSolvers; }

const std::vector<std::string>& rod_solver_names() {
  static const std::vector<std::string> names = names_of(rod_solvers());
  return names;
}

std::string name_of(RodSolver id) { return name_of(rod_solvers(), id); }

RodResult run_rod(const Scene& scene, FieldSink* fields) {
  return entry_of(rod_solvers(), scene.solver.rod).run(scene, fields);
}

}  // namespace smawave
