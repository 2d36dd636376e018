#include "fluidbed/dem/contact_law.hpp"

#include "fluidbed/core/simd_dispatch.hpp"

namespace fluidbed {

double contact_duration(double k_n, double eta_n, double m_eff_kg) {
  const double omega0_sq = k_n / m_eff_kg;
  const double damping_rate = eta_n / (2.0 * m_eff_kg);
  constexpr double kPi = 3.14159265358979323846;
  return kPi / std::sqrt(omega0_sq - damping_rate * damping_rate);
}

ContactLaw make_contact_law(const ContactSettings& config, double particle_mass_kg) {
  // A wall is a body of infinite mass: the pair's reduced mass is the particle's.
  auto coefficients = [&](double e_n, double m_eff_kg, double mu) {
    ContactCoefficients c;
    c.k_n = config.k_n;
    c.eta_n = normal_damping(e_n, m_eff_kg, config.k_n);
    c.k_t = config.k_t;
    c.eta_t = config.eta_t_over_eta_n * c.eta_n;
    c.mu = mu;
    return c;
  };
  ContactLaw law;
  law.particle = coefficients(config.e_n, 0.5 * particle_mass_kg, config.mu);
  law.wall = coefficients(config.e_n_wall, particle_mass_kg, config.mu_wall);
  return law;
}

FLUIDBED_DISPATCHED
void contact_forces(const ContactCoefficients& c, double dt_s, ContactBatch& b, std::size_t count) {
  // Distinct arrays: restrict lets the compiler keep the loop free of alias checks.
  double *__restrict nx = b.nx.data(), *__restrict ny = b.ny.data(), *__restrict nz = b.nz.data();
  double *__restrict vx = b.vx.data(), *__restrict vy = b.vy.data(), *__restrict vz = b.vz.data();
  double *__restrict sx = b.sx.data(), *__restrict sy = b.sy.data(), *__restrict sz = b.sz.data();
  double *__restrict fx = b.fx.data(), *__restrict fy = b.fy.data(), *__restrict fz = b.fz.data();
  const double* __restrict overlap = b.overlap.data();
#pragma omp simd
  for (std::size_t k = 0; k < count; ++k) {
    contact_law(c, dt_s, nx[k], ny[k], nz[k], overlap[k], vx[k], vy[k], vz[k], sx[k], sy[k], sz[k], fx[k], fy[k], fz[k]);
  }
}

}  // namespace fluidbed
