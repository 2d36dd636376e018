#pragma once
// The stages of the pair loop (DemSolver::compute_forces) over a batch of pairs, each a loop
// without branches that vectorises: the fine search over listed pairs, then the contact geometry
// of the touching ones (the contact law, contact_law.hpp, follows). They read particle arrays of
// Vec3 as plain xyz triples. Compiled for AVX-512 and AVX2 besides the baseline x86-64 and picked
// at load time, so the default build runs on any x86-64 and uses wide
// registers where the machine has them (core/simd_dispatch.hpp).
#include <cstddef>

#include "fluidbed/dem/contact_law.hpp"

namespace fluidbed {

// Listed pairs [first, first + count): pair q's particles are rows[first + q] and
// partners[first + q]; writes the closest-point parameters to batch.t1[q], batch.t2[q] and the
// squared shaft distance to batch.distance_sq[q] (segment_distance.hpp).
void fine_search(const double* position_xyz, const double* axis_xyz, double half_shaft_m, const int* rows,
                 const int* partners, std::size_t first, std::size_t count, ContactBatch& batch);

// Contacts [0, count) of the batch, each the listed pair batch.pair[c] (>= first, with the fine
// search's results at index pair - first): the normal (from the row's particle to the partner),
// overlap, lever arms, the velocity of the first relative to the second at the contact point, and
// the pair's tangential spring, ready for contact_forces(). Shafts that (nearly) intersect get no
// normal here (DemSolver fixes those rare contacts up).
void contact_geometry(const double* position_xyz, const double* axis_xyz, const double* velocity_xyz,
                      const double* angular_velocity_xyz, const double* pair_spring_xyz, const int* rows,
                      const int* partners, std::size_t first, double contact_range_m, ContactBatch& batch,
                      std::size_t count);

}  // namespace fluidbed
