#pragma once
// The method-of-lines rod on SUNDIALS (issue [mol]).
#include "smawave/core/result.hpp"
#include "smawave/scene/scene.hpp"

namespace smawave {
RodResult run_mol(const Scene& scene);
const std::vector<std::string>& mol_integrator_names();
}  // namespace smawave
