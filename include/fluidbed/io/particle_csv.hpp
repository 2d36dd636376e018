#pragma once
// Hand-made initial states: a CSV with a header naming the columns x,y,z (centre, m),
// ux,uy,uz (axis, any length > 0) and, optionally, vx,vy,vz (m/s) and wx,wy,wz (rad/s).
#include <filesystem>

#include "fluidbed/dem/particle_state.hpp"

namespace fluidbed {

// Throws std::runtime_error naming the file, line and column on any problem.
ParticleState read_particle_csv(const std::filesystem::path& file, const Spherocylinder& shape);

}  // namespace fluidbed
