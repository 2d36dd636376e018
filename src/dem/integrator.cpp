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

namespace {

// The rotation by `angle` about the unit `axis`. A DEM step turns a particle by far less than
// 0.2 rad, where the Taylor series to the 9th order is exact to round-off (the next term is below
// 1e-16 of the value) and much cheaper than sin and cos; larger angles take the library's path.
Quat rotation_about(const Vec3& axis, double angle) {
  const double x = 0.5 * angle;
  double s, c;
  if (std::abs(x) < 0.1) {
    const double x2 = x * x;
    s = x * (1.0 - x2 / 6.0 * (1.0 - x2 / 20.0 * (1.0 - x2 / 42.0 * (1.0 - x2 / 72.0))));
    c = 1.0 - x2 / 2.0 * (1.0 - x2 / 12.0 * (1.0 - x2 / 30.0 * (1.0 - x2 / 56.0 * (1.0 - x2 / 90.0))));
  } else {
    s = std::sin(x);
    c = std::cos(x);
  }
  return Quat(c, s * axis.x(), s * axis.y(), s * axis.z());
}

}  // namespace

Quat free_rotation(const Quat& q, const Vec3& angular_momentum, const Spherocylinder& shape, double dt_s) {
  return free_rotation(q, angular_momentum, InverseInertia(shape), dt_s);
}

Quat free_rotation(const Quat& q, const Vec3& angular_momentum, const InverseInertia& inv, double dt_s) {
  const double l_size = angular_momentum.norm();
  if (l_size == 0.0) return q;
  const Vec3 axis = q * Vec3::UnitZ();
  const double precession_angle = l_size * inv.across * dt_s;
  const double spin_angle = angular_momentum.dot(axis) * (inv.axial - inv.across) * dt_s;
  const Quat precession = rotation_about(angular_momentum / l_size, precession_angle);
  const Quat spin = rotation_about(Vec3::UnitZ(), spin_angle);  // body frame: applied on the right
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
