#pragma once
// The deepest particle-particle overlap of a state, without a Verlet list: for states read from
// files (which may hold particles inside one another) and for naming the culprit of a blow-up.
#include <cstddef>
#include <optional>

#include "fluidbed/core/shape.hpp"
#include "fluidbed/core/vec.hpp"
#include "fluidbed/dem/particle_state.hpp"

namespace fluidbed {

struct PairOverlap {
  std::size_t i = 0, j = 0;  // particle indices
  double overlap_m = 0.0;    // 2R minus the shaft distance
};

// A cell list, O(N); nullopt if none touch. Particles with non-finite positions are skipped.
std::optional<PairOverlap> deepest_pair_overlap(const ParticleState& p, const Spherocylinder& shape, const Vec3& box_m);

}  // namespace fluidbed
