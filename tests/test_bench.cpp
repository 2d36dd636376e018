// The tiled beds of the scaling benchmark: same structure, no contact across copies.
#include <gtest/gtest.h>

#include "fluidbed/tools/bench.hpp"
#include "fluidbed/dem/dem_solver.hpp"
#include "fluidbed/dem/insertion.hpp"
#include "fluidbed/core/shape.hpp"

namespace fluidbed {
namespace {

TEST(Bench, TiledBedKeepsEveryCopyInsideItsOwnBoxAndApartFromTheOthers) {
  Spherocylinder shape;
  shape.radius_m = 0.0015;
  shape.shaft_length_m = 0.009;
  shape.density_kg_m3 = 1297;
  DemSettings s;
  s.box_m = Vec3(0.03, 0.03, 0.1);
  s.shape = shape;
  s.skin_m = 0.5 * shape.width();
  s.gravity_m_s2 = Vec3(0, 0, -9.81);
  InsertionSettings generate;
  generate.count = 60;
  generate.region_max = s.box_m;
  // Settled rods resting against the walls are the worst case for touching copies.
  ParticleState bed = insert_random_particles(generate, shape);
  DemSolver original(s);
  original.initialize(bed);
  for (int step = 0; step < 30000; ++step) original.step(bed);
  ASSERT_GT(original.contact_stats().particle_contacts, 20u);
  ASSERT_GT(original.contact_stats().wall_contacts, 20u);

  Vec3 box = s.box_m;
  const ParticleState tiled = tile_bed(bed, shape, box, 2);
  ASSERT_EQ(tiled.size(), 8 * bed.size());
  EXPECT_GT(box.x(), 2 * s.box_m.x());
  EXPECT_DOUBLE_EQ(box.z(), 2 * s.box_m.z());
  DemSettings big = s;
  big.box_m = box;
  DemSolver dem(big);
  ParticleState copy = tiled;
  dem.initialize(copy);
  // Contacts only within copies: eight times the original's, no deeper overlap.
  EXPECT_EQ(dem.contact_stats().particle_contacts, 8 * original.contact_stats().particle_contacts);
  EXPECT_LE(dem.contact_stats().max_overlap_m, original.contact_stats().max_overlap_m + 1e-15);
  for (std::size_t i = 0; i < tiled.size(); ++i) {
    for (int a = 0; a < 3; ++a) {
      EXPECT_GT(tiled.position[i][a], 0.0);
      EXPECT_LT(tiled.position[i][a], box[a]);
    }
  }
}

}  // namespace
}  // namespace fluidbed
