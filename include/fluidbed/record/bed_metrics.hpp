#pragma once
// Whole-bed numbers for reports: height, packing, containment.
#include <vector>

#include "fluidbed/cfd/mac_grid.hpp"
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

// The slug indicator: the largest cross-section mean void fraction among the cell layers that lie
// wholly below the bed height. A void that spans the column's cross-section under a plug of rods
// (a slug) drives it towards 1; bubbles narrower than the column leave it near the dense bed's
// value. NaN when no layer lies below the bed height. void_fraction: per cell, MacGrid index.
double largest_layer_void_fraction_below(const MacGrid& grid, const std::vector<double>& void_fraction,
                                         double bed_height_m);

}  // namespace fluidbed
