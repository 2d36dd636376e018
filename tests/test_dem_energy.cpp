#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "dem_test_support.hpp"
#include "fluidbed/dem/dem_solver.hpp"

namespace fluidbed {
namespace {

// e_n = 1 and mu = 0 make every contact conservative: the kinetic (translational + rotational)
// plus the elastic spring energy of a closed box of colliding rods stays constant up to the
// integrator's error, here over 1 s (about 2000 collisions). Velocity Verlet makes an error of
// random sign at each contact's onset and end (where the force's slope jumps), so the drift is a
// random walk over collisions: at dt = 1e-5 s (31 steps per contact) it reaches 3.3e-3 here, at
// 5e-6 s (62 steps) 6.7e-4, which is the step this test holds to 1e-3 (docs/validation.md).
TEST(DemEnergy, ElasticFrictionlessBoxConservesEnergy) {
  const Spherocylinder shape = testing::paper_particle();
  DemSettings s = testing::free_space_settings(shape, Vec3(0.04, 0.04, 0.04));
  s.dt_s = 5e-6;
  s.contact.e_n = 1.0;
  s.contact.e_n_wall = 1.0;
  s.contact.mu = 0.0;
  s.contact.mu_wall = 0.0;
  std::mt19937_64 rng(5);
  std::normal_distribution<double> normal(0.0, 1.0);
  ParticleState p;
  const int per_side = 3;
  p.resize(per_side * per_side * per_side);
  int i = 0;
  for (int a = 0; a < per_side; ++a)
    for (int b = 0; b < per_side; ++b)
      for (int c = 0; c < per_side; ++c, ++i) {
        p.id[i] = i;
        p.position[i] = Vec3(0.0067 + 0.0133 * a, 0.0067 + 0.0133 * b, 0.0067 + 0.0133 * c);
        // Upright rods 13 mm apart would touch; tilt each one randomly within 45 degrees of x-y.
        const Vec3 axis(normal(rng), normal(rng), 0.5 * normal(rng));
        p.orientation[i] = orientation_from_axis(axis);
        p.velocity[i] = 0.5 * Vec3(normal(rng), normal(rng), normal(rng));
        p.angular_momentum[i] = angular_momentum_from_velocity(
            50.0 * Vec3(normal(rng), normal(rng), normal(rng)), p.axis(i), shape);
      }
  DemSolver dem(s);
  dem.initialize(p);
  ASSERT_EQ(dem.contact_stats().particle_contacts, 0u) << "start without overlaps";
  auto total_energy = [&]() {
    return translational_kinetic_energy(p, shape) + rotational_kinetic_energy(p, shape) +
           dem.contact_potential_energy(p);
  };
  const double e0 = total_energy();
  double worst = 0.0;
  std::size_t collisions_seen = 0;
  for (int step = 1; step <= 200000; ++step) {
    dem.step(p);
    collisions_seen += dem.contact_stats().particle_contacts > 0;
    if (step % 200 == 0) worst = std::max(worst, std::abs(total_energy() / e0 - 1.0));
  }
  EXPECT_LT(worst, 1e-3);
  EXPECT_GT(collisions_seen, 1000u) << "the box must actually be colliding";
  for (std::size_t k = 0; k < p.size(); ++k) {
    for (int a = 0; a < 3; ++a) {
      ASSERT_GT(p.position[k][a], 0.0);
      ASSERT_LT(p.position[k][a], s.box_m[a]);
    }
  }
}

}  // namespace
}  // namespace fluidbed
