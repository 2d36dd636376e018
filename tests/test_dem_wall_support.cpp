// The walls' vertical force on the particles (ContactStats, the time series' wall_force_z_N): at
// rest the bed's whole weight stands on the walls.
#include <gtest/gtest.h>

#include "dem_test_support.hpp"
#include "fluidbed/dem/dem_solver.hpp"
#include "fluidbed/dem/insertion.hpp"

namespace fluidbed {
namespace {

TEST(DemWallSupport, SettledBedWeighsOnTheWalls) {
  const Spherocylinder shape = testing::paper_particle();
  DemSettings s = testing::free_space_settings(shape, Vec3(0.03, 0.03, 0.1));
  s.gravity_m_s2 = Vec3(0, 0, -9.81);
  InsertionSettings insert;
  insert.count = 60;
  insert.region_min = Vec3::Zero();
  insert.region_max = Vec3(0.03, 0.03, 0.08);
  insert.seed = 3;
  ParticleState p = insert_random_particles(insert, shape);
  DemSolver dem(s);
  dem.initialize(p);
  // 0.4 s: the rods fall at most 8 cm (0.13 s) and come to rest in the damped contacts.
  for (int step = 0; step < 40000; ++step) dem.step(p);
  const double weight = static_cast<double>(p.size()) * shape.mass() * 9.81;
  const double kinetic = translational_kinetic_energy(p, shape) + rotational_kinetic_energy(p, shape);
  ASSERT_LT(kinetic, 1e-3 * weight * shape.width()) << "not at rest";
  // Sum of forces on the bed = total momentum change; at rest the walls carry the weight to the
  // resting bed's residual acceleration (a fraction of a percent).
  EXPECT_NEAR(dem.contact_stats().wall_force_z_N / weight, 1.0, 5e-3);
  // The side walls hold a share through friction, the floor the rest; neither can exceed the total.
  EXPECT_GE(dem.contact_stats().side_wall_force_z_N, -1e-6 * weight);
  EXPECT_LT(dem.contact_stats().side_wall_force_z_N, dem.contact_stats().wall_force_z_N);
}

// Free flight, no wall in reach: no wall force.
TEST(DemWallSupport, NoWallNoForce) {
  const Spherocylinder shape = testing::paper_particle();
  DemSettings s = testing::free_space_settings(shape);
  s.gravity_m_s2 = Vec3(0, 0, -9.81);
  ParticleState p = testing::particles({{Vec3(0.05, 0.05, 0.05), Vec3::UnitX()}});
  DemSolver dem(s);
  dem.initialize(p);
  for (int step = 0; step < 100; ++step) dem.step(p);
  EXPECT_EQ(dem.contact_stats().wall_force_z_N, 0.0);
  EXPECT_EQ(dem.contact_stats().wall_contacts, 0u);
}

}  // namespace
}  // namespace fluidbed
