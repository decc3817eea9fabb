#include "smawave/rod/mol.hpp"
#include "smawave/core/error.hpp"
// placeholder: implemented by the [mol] issue
namespace smawave {
RodResult run_mol(const Scene&) { throw InternalError("mol solver not implemented yet"); }
const std::vector<std::string>& mol_integrator_names() { static const std::vector<std::string> n{"erk","imex","mri","bdf"}; return n; }
}
