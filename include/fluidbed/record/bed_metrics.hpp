#pragma once
// Whole-bed numbers for reports: height, packing, containment.
#include "fluidbed/dem/particle_state.hpp"

namespace fluidbed {

struct BedMetrics {
  double height_m = 0.0;          // 99th percentile of the particles' highest points
  double solid_fraction = 0.0;    // particle volume / (box cross-section x height)
  double kinetic_energy_J = 0.0;  // translational + rotational
  std::size_t outside_box = 0;    // particles with a shaft end outside the box
};

// Robust to a few particles bouncing above the bed, unlike the maximum.
double bed_height(const ParticleState& p, const Spherocylinder& shape);
BedMetrics bed_metrics(const ParticleState& p, const Spherocylinder& shape, const Vec3& box_m);

}  // namespace fluidbed
