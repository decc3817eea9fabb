#include "smawave/rod/run.hpp"

#include "smawave/core/error.hpp"
#include "smawave/reference/reference.hpp"
#include "smawave/rod/mol.hpp"
#include "smawave/rod/mpm.hpp"

namespace smawave {

RodResult run_rod(const Scene& scene, FieldSink* fields) {
  if (scene.solver.rod == "mpm") return run_mpm(scene, fields);
  if (scene.solver.rod == "mol") return run_mol(scene, fields);
  if (scene.solver.rod == "reference") {
    if (fields)
      throw InputError(scene.source, "output.fields", "\"hdf5\"",
                       "the exact reference has no cells or particles to write (full fields: mpm or mol)");
    return run_reference(scene);
  }
  throw InputError(scene.source, "solver.rod", scene.solver.rod,
                   "unknown rod solver (known: mpm, mol, reference)");
}

}  // namespace smawave
