#pragma once
// Small builders shared by the DEM tests: hand-placed particles without a config file.
#include "fluidbed/dem/dem_solver.hpp"

namespace fluidbed::testing {

inline Spherocylinder paper_particle() { return Spherocylinder::from_length_width(0.012, 0.003, 1297.0); }

inline DemSettings free_space_settings(const Spherocylinder& shape, const Vec3& box = Vec3(0.1, 0.1, 0.1)) {
  DemSettings s;
  s.box_m = box;
  s.gravity_m_s2 = Vec3::Zero();
  s.shape = shape;
  s.dt_s = 1e-5;
  s.skin_m = 0.5 * shape.width();
  return s;
}

inline ParticleState particles(std::initializer_list<std::pair<Vec3, Vec3>> centre_and_axis) {
  ParticleState p;
  p.resize(centre_and_axis.size());
  std::size_t i = 0;
  for (const auto& [centre, axis] : centre_and_axis) {
    p.id[i] = static_cast<std::int64_t>(i);
    p.position[i] = centre;
    p.orientation[i] = orientation_from_axis(axis);
    ++i;
  }
  return p;
}

}  // namespace fluidbed::testing
