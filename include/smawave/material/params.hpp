#pragma once
// Material parameters of the NiTi model (Cui et al., Materials 2018, Tables 2 and 3), in SI.
// Case-file keys spell the unit (E_A_MPa, ...); the io layer converts. See docs/model.md.
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "smawave/core/registry.hpp"

namespace smawave {

// Which physics a scene needs. Both flows off: elastic, and no inelastic code is entered.
struct Physics {
  bool transformation = true;
  bool plasticity = true;
  bool rate_dependence = true;  // eqs. (22a,b) and C3; off: thresholds at their reference values
  bool elastic() const noexcept { return !transformation && !plasticity; }
};

// Where the strain rate of eqs. (22a,b) comes from (docs/model.md: nominal by default).
enum class RateSource { nominal, local };
std::span<const NamedChoice<RateSource>> rate_sources();  // material.rate_source: "nominal", "local"
inline std::span<const NamedChoice<RateSource>> registry_of(RateSource) { return rate_sources(); }

struct MaterialParams {
  std::string preset;          // "niti-tension", "niti-compression" or "custom"
  double E_A = 53453e6;        // Pa, austenite Young's modulus (E_A0)
  double E_M = 9280e6;         // Pa, martensite Young's modulus (E_M0)
  double nu_A = 0.3, nu_M = 0.3;
  double sigma_s0_tr = 380e6;  // Pa, transformation start stress at the reference rate
  double sigma_f0_tr = 552e6;  // Pa, transformation finish stress at the reference rate
  double sigma_y0_p = 730e6;   // Pa, initial plastic yield stress
  double eps_m = 0.044;        // maximum transformation strain (uniaxial)
  double C_A = 3.7e6;          // Pa/K, temperature slope of sigma_s (m1 = C_A / sigma_s0)
  double C_M = 5.4e6;          // Pa/K, temperature slope of sigma_f (m2 = C_M / sigma_f0)
  double C1 = 0.038;           // rate sensitivity of sigma_s, eq. (22a): ln form
  double C2 = 0.075;           // rate sensitivity of sigma_f, eq. (22b): linear form
  double C3 = 0.012;           // rate sensitivity of sigma_y: sigma_y0 [1 + C3 ln(rate/rate0)]
  double k1 = 400e6;           // Pa, back-stress modulus of transformation, eq. (23b)
  double k2 = 600;             // -, recall of the transformation back stress
  double k3 = 400e6;           // Pa, back-stress modulus of plasticity, eq. (34b)
  double k4 = 800;             // -, recall of the plastic back stress
  double Z1 = 10e6;            // Pa, overstress scale of transformation, eq. (18)
  double Z2 = 170e6;           // Pa, overstress scale of plasticity, eq. (31)
  double n1 = 3.0, n2 = 3.0;   // overstress exponents
  double m = 50;               // -, isotropic hardening rate, eq. (33)
  double R1 = 260e6;           // Pa, isotropic hardening saturation, eq. (33)
  double rate_ref = 1000.0;    // 1/s, lambda_dot = rate_ref <F/Z>^n (docs/model.md)
  double nominal_strain_rate = 1000.0;  // 1/s, strain rate used in eqs. (22a,b)
  double ref_strain_rate = 1.0;         // 1/s, eps_dot_0 of eqs. (22a,b)
  RateSource rate_source = RateSource::nominal;
  double temperature = 293.15;  // K
  double T0 = 293.15;           // K, reference temperature of the Table values
};

// The registry of built-in presets (material.preset): {name, source, make}.
struct PresetEntry {
  std::string_view name;
  std::string_view source;  // where its values come from
  MaterialParams (*make)();
};
std::span<const PresetEntry> presets();
// Throws InputError (key "material.preset") for an unknown name.
MaterialParams preset(const std::string& name);
std::vector<std::string> preset_names();

}  // namespace smawave
