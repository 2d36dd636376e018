#include "fluidbed/core/shape.hpp"

#include <cmath>

namespace fluidbed {

namespace {
constexpr double kPi = 3.14159265358979323846;
}

Spherocylinder Spherocylinder::from_length_width(double total_length_m, double width_m,
                                                 double density) {
  Spherocylinder s;
  s.radius_m = 0.5 * width_m;
  s.shaft_length_m = total_length_m - width_m;
  s.density_kg_m3 = density;
  return s;
}

double Spherocylinder::volume() const {
  const double R = radius_m, L = shaft_length_m;
  return kPi * R * R * L + 4.0 / 3.0 * kPi * R * R * R;
}

double Spherocylinder::surface() const {
  const double R = radius_m, L = shaft_length_m;
  return 2.0 * kPi * R * L + 4.0 * kPi * R * R;
}

double Spherocylinder::volume_equivalent_diameter() const {
  return std::cbrt(6.0 * volume() / kPi);
}

double Spherocylinder::sphericity() const {
  const double d = volume_equivalent_diameter();
  return kPi * d * d / surface();
}

double Spherocylinder::crosswise_sphericity(double alpha_rad) const {
  const double R = radius_m, L = shaft_length_m;
  const double d = volume_equivalent_diameter();
  const double projected_area = kPi * R * R + 2.0 * R * L * std::abs(std::sin(alpha_rad));
  return 0.25 * kPi * d * d / projected_area;
}

double Spherocylinder::inertia_axial() const {
  const double R = radius_m, L = shaft_length_m, rho = density_kg_m3;
  const double m_cyl = rho * kPi * R * R * L;
  const double m_hemi = rho * 2.0 / 3.0 * kPi * R * R * R;
  return 0.5 * m_cyl * R * R + 2.0 * (2.0 / 5.0) * m_hemi * R * R;
}

double Spherocylinder::inertia_across() const {
  const double R = radius_m, L = shaft_length_m, rho = density_kg_m3;
  const double m_cyl = rho * kPi * R * R * L;
  const double m_hemi = rho * 2.0 / 3.0 * kPi * R * R * R;
  // Each hemisphere: its own inertia about its centroid (83/320 m R^2) shifted by the distance of
  // its centroid (3R/8 beyond the shaft end) from the particle centre.
  const double arm = 0.5 * L + 3.0 * R / 8.0;
  return m_cyl * (R * R / 4.0 + L * L / 12.0) + 2.0 * (83.0 / 320.0 * m_hemi * R * R + m_hemi * arm * arm);
}

}  // namespace fluidbed
