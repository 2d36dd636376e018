#pragma once
// Velocity Verlet for translation; for rotation the same kick-drift-kick splitting with the drift
// being the exact torque-free motion of a symmetric top (I_x = I_y = I_across, I_z = I_axial):
// a rotation about the fixed angular momentum L at rate |L|/I_across composed with a spin about
// the body axis at rate (L.u)(1/I_axial - 1/I_across). Torque-free rotation therefore conserves
// L and the kinetic energy to round-off, whatever the step.
#include "fluidbed/dem/particle_state.hpp"

namespace fluidbed {

// v += dt/2 F/m, L += dt/2 T.
void half_kick(ParticleState& p, const Spherocylinder& shape, double dt_s);
// x += dt v; q advanced by the exact torque-free rotation over dt.
void drift_and_rotate(ParticleState& p, const Spherocylinder& shape, double dt_s);
// The torque-free flow of one orientation over dt.
Quat free_rotation(const Quat& q, const Vec3& angular_momentum, const Spherocylinder& shape, double dt_s);
Quat free_rotation(const Quat& q, const Vec3& angular_momentum, const InverseInertia& inverse_inertia, double dt_s);

}  // namespace fluidbed
