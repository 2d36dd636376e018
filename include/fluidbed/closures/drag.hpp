#pragma once
// Drag closures (MODEL.md section 4, Eqs. 9-11): pure functions of dimensionless groups.
#include <cmath>

namespace fluidbed::closures {

// Hoelzer & Sommerfeld (2008) drag coefficient of a non-spherical particle (Eq. 9).
// sphericity: Phi; crosswise_sphericity: Phi_perp at the current angle of attack.
inline double hoelzer_sommerfeld_drag_coefficient(double reynolds, double sphericity, double crosswise_sphericity) {
  const double re = reynolds, phi = sphericity, phi_perp = crosswise_sphericity;
  return 8.0 / (re * std::sqrt(phi_perp)) + 16.0 / (re * std::sqrt(phi)) + 3.0 / (std::sqrt(re) * std::pow(phi, 0.75)) +
         0.42 * std::pow(10.0, 0.4 * std::pow(-std::log10(phi), 0.2)) / phi_perp;
}

// Di Felice (1994) exponent chi (Eq. 11).
inline double di_felice_chi(double reynolds) {
  const double x = 1.5 - std::log10(reynolds);
  return 3.7 - 0.65 * std::exp(-0.5 * x * x);
}

// The voidage factor multiplies the single-particle drag as eps^(offset - chi). The paper writes
// offset 1 (Eq. 10); CFDEM's model A uses 2 (with the superficial-velocity form of the force).
// Which one reproduces the measured U_mf is reported in docs/validation.md.
inline constexpr double kDiFeliceExponentOffsetPaper = 1.0;
inline constexpr double kDiFeliceExponentOffsetCfdem = 2.0;

inline double di_felice_voidage_factor(double void_fraction, double reynolds, double exponent_offset) {
  return std::pow(void_fraction, exponent_offset - di_felice_chi(reynolds));
}

}  // namespace fluidbed::closures
