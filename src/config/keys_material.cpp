// [material]: the preset and every parameter of Cui et al. (2018), Tables 2 and 3, in the units
// the tables print (MPa, MPa/K, 1/s, K).
#include "smawave/core/error.hpp"
#include "smawave/core/units.hpp"
#include "smawave/material/params.hpp"
#include "schema.hpp"

namespace smawave::config::detail {

namespace {
using S = Scene;
constexpr double MPa = 1e6;

// The preset first, so that the keys after it override it; the elastic constants and thresholds.
void add_material_elastic(std::vector<Key>& k) {
  {
    Key p{"material", "preset", Type::string,
          "parameter set: niti-tension (Table 2) or niti-compression (Table 3); keys after it override it", {}, {}};
    p.set = [](Scene& s, const toml::node& n) {
      auto str = n.as_string();
      if (!str) throw KeyError{"material.preset", node_text(n), "expected a string"};
      try {
        s.material = preset(str->get());
      } catch (const InputError& e) {
        throw KeyError{"material.preset", node_text(n), e.reason()};
      }
    };
    p.get = [](const Scene& s, toml::table& t) { t.insert_or_assign("preset", s.material.preset); };
    p.choices = preset_names();  // the preset registry (material/presets.cpp)
    k.push_back(std::move(p));
  }
  k.push_back(number("material", "E_A_MPa", "MPa, austenite Young's modulus",
                     [](S& s) -> double& { return s.material.E_A; }, MPa, positive));
  k.push_back(number("material", "E_M_MPa", "MPa, martensite Young's modulus",
                     [](S& s) -> double& { return s.material.E_M; }, MPa, positive));
  k.push_back(number("material", "nu_A", "-, austenite Poisson ratio",
                     [](S& s) -> double& { return s.material.nu_A; }, 1.0, poisson));
  k.push_back(number("material", "nu_M", "-, martensite Poisson ratio",
                     [](S& s) -> double& { return s.material.nu_M; }, 1.0, poisson));
  k.push_back(number("material", "sigma_s0_tr_MPa", "MPa, transformation start stress",
                     [](S& s) -> double& { return s.material.sigma_s0_tr; }, MPa, positive));
  k.push_back(number("material", "sigma_f0_tr_MPa", "MPa, transformation finish stress",
                     [](S& s) -> double& { return s.material.sigma_f0_tr; }, MPa, positive));
  k.push_back(number("material", "sigma_y0_p_MPa", "MPa, initial plastic yield stress",
                     [](S& s) -> double& { return s.material.sigma_y0_p; }, MPa, positive));
  k.push_back(number("material", "eps_m", "-, maximum transformation strain",
                     [](S& s) -> double& { return s.material.eps_m; }, 1.0, positive));
  k.push_back(number("material", "C_A_MPa_per_K", "MPa/K, temperature slope of sigma_s",
                     [](S& s) -> double& { return s.material.C_A; }, MPa));
  k.push_back(number("material", "C_M_MPa_per_K", "MPa/K, temperature slope of sigma_f",
                     [](S& s) -> double& { return s.material.C_M; }, MPa));
  k.push_back(number("material", "C1", "-, rate sensitivity of sigma_s (eq. 22a)",
                     [](S& s) -> double& { return s.material.C1; }, 1.0));
  k.push_back(number("material", "C2", "-, rate sensitivity of sigma_f (eq. 22b)",
                     [](S& s) -> double& { return s.material.C2; }, 1.0));
  k.push_back(number("material", "C3", "-, rate sensitivity of sigma_y",
                     [](S& s) -> double& { return s.material.C3; }, 1.0));
}

// Back stresses, overstress flow, hardening, rate dependence and temperature.
void add_material_flow(std::vector<Key>& k) {
  k.push_back(number("material", "k1_MPa", "MPa, transformation back-stress modulus",
                     [](S& s) -> double& { return s.material.k1; }, MPa, nonnegative));
  k.push_back(number("material", "k2", "-, transformation back-stress recall",
                     [](S& s) -> double& { return s.material.k2; }, 1.0, nonnegative));
  k.push_back(number("material", "k3_MPa", "MPa, plastic back-stress modulus",
                     [](S& s) -> double& { return s.material.k3; }, MPa, nonnegative));
  k.push_back(number("material", "k4", "-, plastic back-stress recall",
                     [](S& s) -> double& { return s.material.k4; }, 1.0, nonnegative));
  k.push_back(number("material", "Z1_MPa", "MPa, transformation overstress scale (eq. 18)",
                     [](S& s) -> double& { return s.material.Z1; }, MPa, positive));
  k.push_back(number("material", "Z2_MPa", "MPa, plastic overstress scale (eq. 31)",
                     [](S& s) -> double& { return s.material.Z2; }, MPa, positive));
  k.push_back(number("material", "n1", "-, transformation overstress exponent",
                     [](S& s) -> double& { return s.material.n1; }, 1.0, positive));
  k.push_back(number("material", "n2", "-, plastic overstress exponent",
                     [](S& s) -> double& { return s.material.n2; }, 1.0, positive));
  k.push_back(number("material", "m", "-, isotropic hardening rate (eq. 33)",
                     [](S& s) -> double& { return s.material.m; }, 1.0, nonnegative));
  k.push_back(number("material", "R1_MPa", "MPa, isotropic hardening saturation (eq. 33)",
                     [](S& s) -> double& { return s.material.R1; }, MPa, nonnegative));
  k.push_back(number("material", "rate_ref_per_s", "1/s, lambda_dot = rate_ref <F/Z>^n",
                     [](S& s) -> double& { return s.material.rate_ref; }, 1.0, positive));
  k.push_back(number("material", "nominal_strain_rate_per_s",
                     "1/s, strain rate of eqs. (22a,b) (rate_source = nominal)",
                     [](S& s) -> double& { return s.material.nominal_strain_rate; }, 1.0, positive));
  k.push_back(number("material", "ref_strain_rate_per_s", "1/s, eps_dot_0 of eqs. (22a,b)",
                     [](S& s) -> double& { return s.material.ref_strain_rate; }, 1.0, positive));
  k.push_back(choice("material", "rate_source",
                     "strain rate in the rate-dependent thresholds (eqs. 22a,b): the scene's nominal rate or the point's "
                     "local rate",
                     std::function([](S& s) -> RateSource& { return s.material.rate_source; }), rate_sources()));
  k.push_back(number("material", "temperature_K", "K, temperature of the scene",
                     [](S& s) -> double& { return s.material.temperature; }, 1.0, positive));
  k.push_back(number("material", "T0_K", "K, reference temperature of the tables",
                     [](S& s) -> double& { return s.material.T0; }, 1.0, positive));
}

}  // namespace

void add_material_keys(std::vector<Key>& k) {
  add_material_elastic(k);
  add_material_flow(k);
}

}  // namespace smawave::config::detail
