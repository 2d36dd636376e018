#pragma once
// Contact force law (MODEL.md Eqs. 3-5): linear spring-dashpot along the normal, tangential spring
// with history and dashpot capped by Coulomb friction. One law for particle-particle and
// particle-wall contacts; a wall is a body of infinite mass at rest.
#include <cmath>

#include "fluidbed/core/vec.hpp"

namespace fluidbed {

// The contact parameters of a run (dem.contact in a config).
struct ContactSettings {
  double k_n = 5000.0;          // N/m, normal spring
  double k_t = 5000.0 * 2 / 7;  // N/m, tangential spring
  double e_n = 0.9;             // particle-particle normal restitution
  double e_n_wall = 0.9;        // particle-wall normal restitution
  double mu = 0.3;              // particle-particle Coulomb friction
  double mu_wall = 0.3;         // particle-wall Coulomb friction
  double eta_t_over_eta_n = 1.0;
};

// Normal dashpot that gives restitution e_n for a pair of reduced mass m_eff (Eq. 3 text).
inline double normal_damping(double e_n, double m_eff_kg, double k_n) {
  const double log_e = std::log(e_n);
  constexpr double kPi = 3.14159265358979323846;
  return -2.0 * log_e * std::sqrt(m_eff_kg * k_n) / std::sqrt(kPi * kPi + log_e * log_e);
}

// Duration of a head-on contact of the undamped-frequency form, for time-step checks.
double contact_duration(double k_n, double eta_n, double m_eff_kg);

struct ContactCoefficients {
  double k_n = 0.0, eta_n = 0.0, k_t = 0.0, eta_t = 0.0, mu = 0.0;
};

struct ContactLaw {
  ContactCoefficients particle;  // particle-particle, reduced mass m/2
  ContactCoefficients wall;      // particle-wall, reduced mass m
};

ContactLaw make_contact_law(const ContactSettings& config, double particle_mass_kg);

// Force on body 1 from body 2 at one contact. normal points from 1 to 2; overlap > 0;
// v12 is the velocity of body 1 relative to body 2 at the contact point. tangential_spring is
// this contact's accumulated elastic tangential displacement: rotated into the current tangent
// plane, advanced by v12_t dt, and rescaled when the Coulomb cap holds.
__attribute__((always_inline)) inline Vec3 contact_force(const ContactCoefficients& c, const Vec3& normal, double overlap_m,
                          const Vec3& v12, double dt_s, Vec3& tangential_spring) {
  const double vn = v12.dot(normal);
  const double fn = c.k_n * overlap_m + c.eta_n * vn;  // > 0 pushes the bodies apart
  const Vec3 vt = v12 - vn * normal;

  // Keep only the part of the old spring in the current tangent plane, at its old length, so a
  // rotating contact frame does not create or destroy stored elastic energy.
  const double old_length_sq = tangential_spring.squaredNorm();
  if (old_length_sq > 0.0) {
    tangential_spring -= tangential_spring.dot(normal) * normal;
    const double new_length_sq = tangential_spring.squaredNorm();
    if (new_length_sq > 0.0) tangential_spring *= std::sqrt(old_length_sq / new_length_sq);
  }
  tangential_spring += vt * dt_s;

  Vec3 ft = -c.k_t * tangential_spring - c.eta_t * vt;
  const double ft_cap = c.mu * std::abs(fn);
  const double ft_size_sq = ft.squaredNorm();
  if (ft_size_sq > ft_cap * ft_cap) {
    ft *= ft_cap / std::sqrt(ft_size_sq);
    // Sliding: the spring keeps only the elastic part that the capped force implies.
    if (c.k_t > 0.0) tangential_spring = -(ft + c.eta_t * vt) / c.k_t;
  }
  return -fn * normal + ft;
}

}  // namespace fluidbed
