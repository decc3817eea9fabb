#pragma once
// The scene the analysis tests measure in: the NiTi tension material (Table 2), transformation
// and plasticity without rate dependence, a 1 m rod of 6450 kg/m^3.
#include "smawave/material/model.hpp"
#include "smawave/scene/scene.hpp"

namespace smawave::test {

inline Scene tension_scene() {
  Scene sc;
  sc.material = preset("niti-tension");
  sc.physics = Physics{true, true, false};
  sc.rod.length = 1.0;
  sc.rod.density = 6450.0;
  return sc;
}

}  // namespace smawave::test
