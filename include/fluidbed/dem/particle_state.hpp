#pragma once
// Particle state as structure-of-arrays: one array per quantity, so the hot loops stream over
// contiguous memory and OpenMP splits them by index. All particles share one shape.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "fluidbed/core/shape.hpp"
#include "fluidbed/core/vec.hpp"

namespace fluidbed {

// Below this many particles a step is a few microseconds and OpenMP's fork/join would dominate.
inline constexpr std::size_t kParallelMinParticles = 512;

struct ParticleState {
  std::vector<std::int64_t> id;
  std::vector<Vec3> position;          // m, centre of mass
  std::vector<Quat> orientation;       // body z axis is the symmetry axis
  std::vector<Vec3> velocity;          // m/s
  std::vector<Vec3> angular_momentum;  // kg m^2/s, space frame (conserved exactly when torque-free)
  std::vector<Vec3> force;             // N, total of the last force evaluation
  std::vector<Vec3> torque;            // N m, space frame

  std::size_t size() const { return position.size(); }
  void resize(std::size_t n);

  Vec3 axis(std::size_t i) const { return orientation[i] * Vec3::UnitZ(); }
};

// Inverse inertia of a symmetric top, for the hot loops (the shape's accessors recompute it).
struct InverseInertia {
  double across = 0.0, axial = 0.0;
  explicit InverseInertia(const Spherocylinder& s) : across(1.0 / s.inertia_across()), axial(1.0 / s.inertia_axial()) {}
};

// Angular velocity of a symmetric top: I^-1 L with I = I_across (1 - u u^T) + I_axial u u^T.
inline Vec3 angular_velocity(const Vec3& angular_momentum, const Vec3& axis, const InverseInertia& inv) {
  return inv.across * angular_momentum + (inv.axial - inv.across) * angular_momentum.dot(axis) * axis;
}
inline Vec3 angular_velocity(const Vec3& angular_momentum, const Vec3& axis, const Spherocylinder& s) {
  return angular_velocity(angular_momentum, axis, InverseInertia(s));
}

inline Vec3 angular_momentum_from_velocity(const Vec3& omega, const Vec3& axis, const Spherocylinder& s) {
  return s.inertia_across() * omega + (s.inertia_axial() - s.inertia_across()) * omega.dot(axis) * axis;
}

double translational_kinetic_energy(const ParticleState& p, const Spherocylinder& s);
double rotational_kinetic_energy(const ParticleState& p, const Spherocylinder& s);

// The rotation that takes the body z axis onto `axis` (shortest arc).
Quat orientation_from_axis(const Vec3& axis);

}  // namespace fluidbed
