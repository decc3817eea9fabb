#pragma once
// Units in one place. SI inside the program; case-file keys spell their unit (E_A_MPa,
// end_time_ms, ...). One function per conversion, each tested.
#include <cmath>

namespace smawave::units {

constexpr double MPa_to_Pa(double v) noexcept { return v * 1.0e6; }
constexpr double Pa_to_MPa(double v) noexcept { return v * 1.0e-6; }
constexpr double ms_to_s(double v) noexcept { return v * 1.0e-3; }
constexpr double s_to_ms(double v) noexcept { return v * 1.0e3; }
constexpr double us_to_s(double v) noexcept { return v * 1.0e-6; }

// Derived quantities, one function each.
// Bar (1D uniaxial stress) wave speed C = sqrt(modulus / density), eq. (65).
inline double bar_speed(double modulus_Pa, double density_kg_m3) {
  return std::sqrt(modulus_Pa / density_kg_m3);
}
// Acoustic impedance rho * C.
inline double impedance(double modulus_Pa, double density_kg_m3) {
  return density_kg_m3 * bar_speed(modulus_Pa, density_kg_m3);
}
// Chord (shock) speed between two states on sigma(eps): sqrt(d_sigma / (rho d_eps)).
inline double chord_speed(double dsigma_Pa, double deps, double density_kg_m3) {
  return std::sqrt(dsigma_Pa / (density_kg_m3 * deps));
}

}  // namespace smawave::units
