#include "fluidbed/dem/integrator.hpp"

#include <cmath>

namespace fluidbed {

void half_kick(ParticleState& p, const Spherocylinder& shape, double dt_s) {
  const double h_over_m = 0.5 * dt_s / shape.mass();
  const double h = 0.5 * dt_s;
  const std::size_t n = p.size();
#pragma omp parallel for schedule(static) if (n > kParallelMinParticles)
  for (std::size_t i = 0; i < n; ++i) {
    p.velocity[i] += h_over_m * p.force[i];
    p.angular_momentum[i] += h * p.torque[i];
  }
}

Quat free_rotation(const Quat& q, const Vec3& angular_momentum, const Spherocylinder& shape, double dt_s) {
  return free_rotation(q, angular_momentum, InverseInertia(shape), dt_s);
}

Quat free_rotation(const Quat& q, const Vec3& angular_momentum, const InverseInertia& inv, double dt_s) {
  const double l_size = angular_momentum.norm();
  if (l_size == 0.0) return q;
  const Vec3 axis = q * Vec3::UnitZ();
  const double precession_angle = l_size * inv.across * dt_s;
  const double spin_angle = angular_momentum.dot(axis) * (inv.axial - inv.across) * dt_s;
  const Quat precession(Eigen::AngleAxisd(precession_angle, angular_momentum / l_size));
  const Quat spin(Eigen::AngleAxisd(spin_angle, Vec3::UnitZ()));  // body frame: applied on the right
  return (precession * q * spin).normalized();
}

void drift_and_rotate(ParticleState& p, const Spherocylinder& shape, double dt_s) {
  const std::size_t n = p.size();
  const InverseInertia inverse_inertia(shape);
#pragma omp parallel for schedule(static) if (n > kParallelMinParticles)
  for (std::size_t i = 0; i < n; ++i) {
    p.position[i] += dt_s * p.velocity[i];
    p.orientation[i] = free_rotation(p.orientation[i], p.angular_momentum[i], inverse_inertia, dt_s);
  }
}

}  // namespace fluidbed
