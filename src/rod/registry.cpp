// The registries of the rod families (include/smawave/rod/registry.hpp). Names are listed in
// the order `smawave keys` prints them. The tables with a make or kernel column live with what
// they make: the MOL integrators in src/rod/mol/steppers.cpp, the limiters in
// src/rod/mol/rod_system.cpp, the SSP tables in src/rod/mol/ssp.cpp, the MPM shapes in src/rod/mpm/mpm.cpp.
#include "smawave/rod/registry.hpp"

namespace smawave {

namespace {
constexpr NamedChoice<MolScheme> kSchemes[] = {{MolScheme::godunov, "godunov"}, {MolScheme::muscl, "muscl"}};
constexpr NamedChoice<MpmUpdate> kUpdates[] = {
    {MpmUpdate::usl, "usl"}, {MpmUpdate::usf, "usf"}, {MpmUpdate::musl, "musl"}};
constexpr NamedChoice<MpmTraction> kTractions[] = {
    {MpmTraction::surface, "surface"}, {MpmTraction::layers, "layers"}, {MpmTraction::boundary_node, "boundary_node"}};
constexpr NamedChoice<MpmStrain> kStrains[] = {{MpmStrain::reference, "reference"}, {MpmStrain::current, "current"}};
}  // namespace

const MolIntegratorEntry& mol_integrator_entry(MolIntegrator id) { return entry_of(mol_integrators(), id); }
const std::vector<std::string>& mol_integrator_names() {
  static const std::vector<std::string> names = names_of(mol_integrators());
  return names;
}
std::span<const NamedChoice<MolScheme>> mol_schemes() { return kSchemes; }
std::span<const NamedChoice<MpmUpdate>> mpm_updates() { return kUpdates; }
std::span<const NamedChoice<MpmTraction>> mpm_tractions() { return kTractions; }
std::span<const NamedChoice<MpmStrain>> mpm_strains() { return kStrains; }

std::string name_of(MolIntegrator v) { return name_of(mol_integrators(), v); }
std::string name_of(MolScheme v) { return name_of(mol_schemes(), v); }
std::string name_of(MolLimiter v) { return name_of(mol_limiters(), v); }
std::string name_of(MolSsp v) { return name_of(mol_ssp_tables(), v); }
std::string name_of(MpmUpdate v) { return name_of(mpm_updates(), v); }
std::string name_of(MpmShape v) { return name_of(mpm_shapes(), v); }
std::string name_of(MpmTraction v) { return name_of(mpm_tractions(), v); }
std::string name_of(MpmStrain v) { return name_of(mpm_strains(), v); }

}  // namespace smawave
