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

void contact_forces(const ContactCoefficients& c, double dt_s, ContactBatch& b, std::size_t count) {
  double* __restrict nx = b.nx.data();
  double* __restrict ny = b.ny.data();
  double* __restrict nz = b.nz.data();
  double* __restrict vx = b.vx.data();
  double* __restrict vy = b.vy.data();
  double* __restrict vz = b.vz.data();
  double* __restrict sx = b.sx.data();
  double* __restrict sy = b.sy.data();
  double* __restrict sz = b.sz.data();
  double* __restrict fx = b.fx.data();
  double* __restrict fy = b.fy.data();
  double* __restrict fz = b.fz.data();
  const double* __restrict overlap = b.overlap.data();
#pragma omp simd
  for (std::size_t k = 0; k < count; ++k) {
    contact_law(c, dt_s, nx[k], ny[k], nz[k], overlap[k], vx[k], vy[k], vz[k], sx[k], sy[k], sz[k], fx[k], fy[k], fz[k]);
  }
}

}  // namespace fluidbed
