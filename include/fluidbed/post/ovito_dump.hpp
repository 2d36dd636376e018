#pragma once
// LAMMPS-style text dump of particle snapshots, which OVITO reads with orientations and shapes:
// columns id type x y z quatw quati quatj quatk shapex shapey shapez radius vx vy vz.
// OVITO maps quat* to Orientation and shape* to Aspherical Shape on import; with the particle
// shape set to Spherocylinder it draws each rod with radius shapex and cylinder length shapez
// along the body z axis (our symmetry axis). Settings: docs/analysis.md.
#include <filesystem>
#include <string>
#include <vector>

#include "fluidbed/io/snapshot.hpp"
#include "fluidbed/core/vec.hpp"

namespace fluidbed {

// One frame (ITEM: TIMESTEP ... ITEM: ATOMS ...) of the snapshot in a box [0, box_m].
std::string ovito_dump_frame(const Snapshot& snapshot, const Vec3& box_m);

// All snapshots, one frame each, in one file (OVITO reads it as a trajectory); atomically.
void write_ovito_dump(const std::filesystem::path& file, const std::vector<std::filesystem::path>& snapshots,
                      const Vec3& box_m);

}  // namespace fluidbed
