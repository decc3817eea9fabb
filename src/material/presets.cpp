// Built-in material presets: Cui et al., Materials 2018, Table 2 (tension) and Table 3
// (compression), by their captions (docs/model.md: the sentence in section 2.5 that swaps them is
// a slip). Stresses as printed in MPa, converted to Pa. k1, k3 are printed as "-" and read as
// MPa (back-stress moduli), k2, k4 dimensionless (docs/model.md). Values not in the tables
// (rate_ref, nominal_strain_rate, ref_strain_rate, T0, temperature) are the project defaults of
// MaterialParams and are documented in docs/model.md.
#include <string>
#include <vector>

#include "smawave/core/error.hpp"
#include "smawave/core/registry.hpp"
#include "smawave/core/units.hpp"
#include "smawave/material/params.hpp"

namespace smawave {

namespace {
using units::MPa_to_Pa;

MaterialParams tension() {
  MaterialParams p;
  p.preset = "niti-tension";
  p.E_A = MPa_to_Pa(53453);     // MPa, Table 2 E_A0
  p.E_M = MPa_to_Pa(9280);      // MPa, Table 2 E_M0
  p.nu_A = 0.3;                 // -,   Table 2
  p.nu_M = 0.3;                 // -,   Table 2
  p.sigma_s0_tr = MPa_to_Pa(380);  // MPa, Table 2 sigma_s0^tr
  p.sigma_f0_tr = MPa_to_Pa(552);  // MPa, Table 2 sigma_f0^tr
  p.sigma_y0_p = MPa_to_Pa(730);   // MPa, Table 2 sigma_y0^p
  p.eps_m = 0.044;              // -,   Table 2
  p.C_A = MPa_to_Pa(3.7);       // MPa/K, Table 2
  p.C_M = MPa_to_Pa(5.4);       // MPa/K, Table 2
  p.C1 = 0.038;                 // -,   Table 2
  p.C2 = 0.075;                 // -,   Table 2
  p.C3 = 0.012;                 // -,   Table 2
  p.k1 = MPa_to_Pa(400);        // "-" in Table 2, read as MPa (docs/model.md)
  p.k2 = 600;                   // -,   Table 2
  p.k3 = MPa_to_Pa(400);        // "-" in Table 2, read as MPa (docs/model.md)
  p.k4 = 800;                   // -,   Table 2
  p.Z1 = MPa_to_Pa(10);         // MPa, Table 2 z1
  p.Z2 = MPa_to_Pa(170);        // MPa, Table 2 z2
  p.n1 = 3.0;                   // -,   Table 2
  p.n2 = 3.0;                   // -,   Table 2
  p.m = 50;                     // -,   Table 2
  p.R1 = MPa_to_Pa(260);        // MPa, Table 2
  p.T0 = 293.15;                // K, reference temperature (not in the paper: room temperature)
  p.temperature = p.T0;         // isothermal at T0 by default (docs/model.md)
  return p;
}

MaterialParams compression() {
  MaterialParams p = tension();
  p.preset = "niti-compression";
  p.E_A = MPa_to_Pa(37130);     // MPa, Table 3 E_A0
  p.E_M = MPa_to_Pa(19280);     // MPa, Table 3 E_M0
  p.nu_A = 0.3;                 // -,   Table 3
  p.nu_M = 0.3;                 // -,   Table 3
  p.sigma_s0_tr = MPa_to_Pa(409);  // MPa, Table 3
  p.sigma_f0_tr = MPa_to_Pa(552);  // MPa, Table 3
  p.sigma_y0_p = MPa_to_Pa(1550);  // MPa, Table 3
  p.eps_m = 0.034;              // -,   Table 3
  p.C_A = 0.0;                  // MPa/K: printed as "-" in Table 3; read as 0 (no temperature
                                // dependence of sigma_s in compression). Matters only if T != T0.
  p.C_M = MPa_to_Pa(5.4);       // MPa/K, Table 3
  p.C1 = 0.0337;                // -,   Table 3
  p.C2 = 0.0002;                // -,   Table 3
  p.C3 = 4e-5;                  // -,   Table 3
  p.k1 = MPa_to_Pa(400);        // "-" in Table 3, read as MPa
  p.k2 = 800;                   // -,   Table 3
  p.k3 = MPa_to_Pa(400);        // "-" in Table 3, read as MPa
  p.k4 = 800;                   // -,   Table 3
  p.Z1 = MPa_to_Pa(10);         // MPa, Table 3
  p.Z2 = MPa_to_Pa(170);        // MPa, Table 3
  p.n1 = 3.0;                   // -,   Table 3
  p.n2 = 3.0;                   // -,   Table 3
  p.m = 250;                    // -,   Table 3
  p.R1 = MPa_to_Pa(50);         // MPa, Table 3
  return p;
}
}  // namespace

namespace {
constexpr PresetEntry kPresets[] = {
    {"niti-tension", "Cui et al. 2018, Table 2 (tension)", tension},
    {"niti-compression", "Cui et al. 2018, Table 3 (compression)", compression},
};
}  // namespace

std::span<const PresetEntry> presets() { return kPresets; }

namespace {
constexpr NamedChoice<RateSource> kRateSources[] = {{RateSource::nominal, "nominal"}, {RateSource::local, "local"}};
}  // namespace
std::span<const NamedChoice<RateSource>> rate_sources() { return kRateSources; }

std::vector<std::string> preset_names() { return names_of(presets()); }

MaterialParams preset(const std::string& name) {
  if (const auto* e = find_entry(presets(), name)) return e->make();
  std::string known;
  for (const auto& n : preset_names()) known += (known.empty() ? "" : ", ") + n;
  throw InputError("", "material.preset", name, "unknown preset (known: " + known + ")");
}

}  // namespace smawave
