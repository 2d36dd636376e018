#include "fluidbed/dem/contact_law.hpp"

namespace fluidbed {

double contact_duration(double k_n, double eta_n, double m_eff_kg) {
  const double omega0_sq = k_n / m_eff_kg;
  const double damping_rate = eta_n / (2.0 * m_eff_kg);
  constexpr double kPi = 3.14159265358979323846;
  return kPi / std::sqrt(omega0_sq - damping_rate * damping_rate);
}

ContactLaw make_contact_law(const ContactSettings& config, double particle_mass_kg) {
  ContactLaw law;
  const double m_pair = 0.5 * particle_mass_kg;
  law.particle.k_n = config.k_n;
  law.particle.eta_n = normal_damping(config.e_n, m_pair, config.k_n);
  law.particle.k_t = config.k_t;
  law.particle.eta_t = config.eta_t_over_eta_n * law.particle.eta_n;
  law.particle.mu = config.mu;
  law.wall.k_n = config.k_n;
  law.wall.eta_n = normal_damping(config.e_n_wall, particle_mass_kg, config.k_n);
  law.wall.k_t = config.k_t;
  law.wall.eta_t = config.eta_t_over_eta_n * law.wall.eta_n;
  law.wall.mu = config.mu_wall;
  return law;
}

}  // namespace fluidbed
