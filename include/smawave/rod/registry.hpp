#pragma once
// The registries of the rod families: the rod solvers (run.hpp) and their variants, the MOL
// integrators with their traits, and the names of the MOL and MPM variants. Each table is the one
// place its names are spelled: the case schema's choices (src/config), --help, `smawave keys`,
// the studies and the tests read it. The enums are declared with the scene (scene/scene.hpp).
#include <memory>
#include <span>
#include <string>

#include <sundials/sundials_nvector.h>  // N_Vector, SUNContext: the MOL steppers' factory arguments

#include "smawave/core/fields.hpp"
#include "smawave/core/registry.hpp"
#include "smawave/core/result.hpp"
#include "smawave/point/integrator.hpp"
#include "smawave/scene/scene.hpp"

// The rod layer's own types behind the make and kernel columns (src/rod/mol, src/rod/mpm).
namespace smawave::mol {
class Stepper;
class RodSystem;
struct LimiterKernels;
struct SspTable;
}  // namespace smawave::mol

namespace smawave {

struct MolIntegratorTraits {
  // Steps at the CFL step with an SSP table (ssp, split, local): no error control; its default
  // step budget (solver.mol_max_steps = 0) is 20 times the CFL step count, else 100 times.
  bool fixed_step = false;
  bool implicit = false;                 // solves the stiff relaxation implicitly
  SundialsPackage package = SundialsPackage::none;
  bool uses_point_integrator = false;    // relaxes flowing cells with solver.point_integrator
};

struct MolIntegratorEntry {
  MolIntegrator id;
  std::string_view name;
  MolIntegratorTraits traits;
  std::unique_ptr<mol::Stepper> (*make)(mol::RodSystem& sys, SUNContext ctx, N_Vector y0);
};
// A MUSCL limiter: its reconstruction kernels (null for "auto", which resolves to another entry).
struct MolLimiterEntry {
  MolLimiter id;
  std::string_view name;
  const mol::LimiterKernels* kernels;
};
// An SSP Runge-Kutta table of the fixed-step MOL integrators: what builds it (null for "auto",
// which resolves to another entry).
struct MolSspEntry {
  MolSsp id;
  std::string_view name;
  mol::SspTable (*make)();
};
// An MPM shape family: the whole MPM run with that shape (the kernel is a template on it).
struct MpmShapeEntry {
  MpmShape id;
  std::string_view name;
  RodResult (*run)(const Scene& scene, FieldSink* fields);
};
std::span<const MolIntegratorEntry> mol_integrators();  // src/rod/mol/steppers.cpp
const MolIntegratorEntry& mol_integrator_entry(MolIntegrator id);
const std::vector<std::string>& mol_integrator_names();

std::span<const NamedChoice<MolScheme>> mol_schemes();
std::span<const MolLimiterEntry> mol_limiters();  // src/rod/mol/rod_system.cpp
std::span<const MolSspEntry> mol_ssp_tables();  // src/rod/mol/ssp.cpp
std::span<const NamedChoice<MpmUpdate>> mpm_updates();
std::span<const MpmShapeEntry> mpm_shapes();  // src/rod/mpm/mpm.cpp
std::span<const NamedChoice<MpmTraction>> mpm_tractions();
std::span<const NamedChoice<MpmStrain>> mpm_strains();

// A value printed back through its registry ("musl", "vanleer", "auto", ...).
std::string name_of(MolIntegrator v);
std::string name_of(MolScheme v);
std::string name_of(MolLimiter v);
std::string name_of(MolSsp v);
std::string name_of(MpmUpdate v);
std::string name_of(MpmShape v);
std::string name_of(MpmTraction v);
std::string name_of(MpmStrain v);

// Each enum's registry, for parse_name<Id>(name) (core/registry.hpp).
inline std::span<const MolIntegratorEntry> registry_of(MolIntegrator) { return mol_integrators(); }
inline std::span<const NamedChoice<MolScheme>> registry_of(MolScheme) { return mol_schemes(); }
inline std::span<const MolLimiterEntry> registry_of(MolLimiter) { return mol_limiters(); }
inline std::span<const MolSspEntry> registry_of(MolSsp) { return mol_ssp_tables(); }
inline std::span<const NamedChoice<MpmUpdate>> registry_of(MpmUpdate) { return mpm_updates(); }
inline std::span<const MpmShapeEntry> registry_of(MpmShape) { return mpm_shapes(); }
inline std::span<const NamedChoice<MpmTraction>> registry_of(MpmTraction) { return mpm_tractions(); }
inline std::span<const NamedChoice<MpmStrain>> registry_of(MpmStrain) { return mpm_strains(); }

}  // namespace smawave
