#include "fluidbed/dem/particle_state.hpp"

namespace fluidbed {

void ParticleState::resize(std::size_t n) {
  id.resize(n);
  position.resize(n, Vec3::Zero());
  orientation.resize(n, Quat::Identity());
  velocity.resize(n, Vec3::Zero());
  angular_momentum.resize(n, Vec3::Zero());
  force.resize(n, Vec3::Zero());
  torque.resize(n, Vec3::Zero());
}

double translational_kinetic_energy(const ParticleState& p, const Spherocylinder& s) {
  double sum = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) sum += p.velocity[i].squaredNorm();
  return 0.5 * s.mass() * sum;
}

double rotational_kinetic_energy(const ParticleState& p, const Spherocylinder& s) {
  double sum = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    sum += angular_velocity(p.angular_momentum[i], p.axis(i), s).dot(p.angular_momentum[i]);
  }
  return 0.5 * sum;
}

Quat orientation_from_axis(const Vec3& axis) {
  return Quat::FromTwoVectors(Vec3::UnitZ(), axis.normalized());
}

}  // namespace fluidbed
