#include <gtest/gtest.h>

#include <cmath>

#include "dem_test_support.hpp"
#include "fluidbed/dem/dem_solver.hpp"

namespace fluidbed {
namespace {

using testing::free_space_settings;
using testing::paper_particle;
using testing::particles;

// Steps until no contact is left (after at least one), at most max_steps.
void run_through_contact(DemSolver& dem, ParticleState& p, int max_steps = 100000) {
  bool touched = false;
  for (int s = 0; s < max_steps; ++s) {
    dem.step(p);
    const auto& c = dem.contact_stats();
    const bool touching = c.particle_contacts + c.wall_contacts > 0;
    touched |= touching;
    if (touched && !touching) return;
  }
  FAIL() << "contact did not end";
}

struct HeadOn {
  const char* name;
  Spherocylinder shape;
  Vec3 axis;  // both particles, approaching along x
};

// The volume-equivalent sphere of the paper particle: same mass, so same contact duration
// (about 31 steps of 1e-5 s at the default k_n), which is what the 1 % below relies on.
Spherocylinder equivalent_sphere() {
  return Spherocylinder{0.5 * paper_particle().volume_equivalent_diameter(), 0.0, 1297.0};
}

// The restitution error is first order in eta_n dt / m_eff: the dashpot force at separation acts
// for a fraction of the last step. At the default dt (31 steps per contact) that is < 1 % for
// e_n >= 0.8; stronger damping needs a finer step, here a quarter of the default.
struct RestitutionCase {
  double e_n;
  double dt_s;
};
const RestitutionCase kRestitutionCases[] = {{0.8, 1e-5}, {0.9, 1e-5}, {0.95, 1e-5}, {1.0, 1e-5},
                                             {0.5, 2.5e-6}, {0.7, 2.5e-6}};

// Two equal particles approaching head-on separate with e_n times their approach speed.
TEST(DemCollision, HeadOnParticlePairReturnsConfiguredRestitution) {
  const Spherocylinder rod = paper_particle();
  const Spherocylinder sphere = equivalent_sphere();
  for (const HeadOn& c : {HeadOn{"side by side", rod, Vec3::UnitZ()},
                          HeadOn{"end to end", rod, Vec3::UnitX()},
                          HeadOn{"crossed", rod, Vec3::UnitY()},
                          HeadOn{"spheres", sphere, Vec3::UnitZ()}}) {
    for (const auto [e_n, dt] : kRestitutionCases) {
      DemSettings s = free_space_settings(c.shape);
      s.contact.e_n = e_n;
      s.dt_s = dt;
      const double reach = c.axis.x() * 0.5 * c.shape.shaft_length_m + c.shape.radius_m;
      ParticleState p = particles({{Vec3(0.05 - reach - 1e-4, 0.05, 0.05), c.axis},
                                   {Vec3(0.05 + reach + 1e-4, 0.05, 0.05), c.axis}});
      p.velocity[0] = Vec3(0.5, 0, 0);
      p.velocity[1] = Vec3(-0.5, 0, 0);
      DemSolver dem(s);
      dem.initialize(p);
      run_through_contact(dem, p);
      const double restitution = (p.velocity[1].x() - p.velocity[0].x()) / 1.0;
      EXPECT_NEAR(restitution / e_n, 1.0, 0.01) << c.name << " e_n=" << e_n;
      // Symmetric impact: no spin, no sideways motion.
      EXPECT_LT(p.angular_momentum[0].norm(), 1e-12) << c.name;
      EXPECT_LT(std::abs(p.velocity[0].y()) + std::abs(p.velocity[0].z()), 1e-12) << c.name;
    }
  }
}

// A particle hitting the floor with one shaft end (axis normal to the wall) or a sphere.
TEST(DemCollision, HeadOnWallImpactReturnsConfiguredRestitution) {
  const Spherocylinder rod = paper_particle();
  const Spherocylinder sphere = equivalent_sphere();
  for (const Spherocylinder& shape : {rod, sphere}) {
    for (const auto [e_n, dt] : kRestitutionCases) {
      DemSettings s = free_space_settings(shape);
      s.contact.e_n_wall = e_n;
      s.dt_s = dt;
      ParticleState p = particles({{Vec3(0.05, 0.05, shape.bounding_radius() + 1e-4), Vec3::UnitZ()}});
      p.velocity[0] = Vec3(0, 0, -1.0);
      DemSolver dem(s);
      dem.initialize(p);
      run_through_contact(dem, p);
      EXPECT_NEAR(p.velocity[0].z() / e_n, 1.0, 0.01) << "L=" << shape.shaft_length_m << " e_n=" << e_n;
    }
  }
}

struct ObliqueResult {
  double normal_impulse = 0.0;          // N s, integral of the normal force
  double normal_impulse_abs = 0.0;      // N s, integral of |normal force|
  double tangential_impulse = 0.0;      // N s, |integral of the tangential force|
  double worst_cap_ratio = 0.0;         // max over steps of |F_t| / (mu |F_n|)
  double contact_tangential_velocity_before = 0.0, contact_tangential_velocity_after = 0.0;
};

// A sphere or an upright rod hits the floor with velocity (vt, 0, -vn); no gravity.
ObliqueResult oblique_wall_impact(const Spherocylinder& shape, double vt, double vn, double mu) {
  DemSettings s = free_space_settings(shape);
  s.contact.mu_wall = mu;
  ParticleState p = particles({{Vec3(0.05, 0.05, shape.bounding_radius() + 1e-5), Vec3::UnitZ()}});
  p.velocity[0] = Vec3(vt, 0, -vn);
  DemSolver dem(s);
  dem.initialize(p);
  ObliqueResult r;
  auto contact_point_velocity = [&]() {
    const Vec3 arm(0, 0, -shape.bounding_radius());
    const Vec3 w = angular_velocity(p.angular_momentum[0], p.axis(0), shape);
    return (p.velocity[0] + w.cross(arm)).x();
  };
  r.contact_tangential_velocity_before = contact_point_velocity();
  Vec3 impulse = Vec3::Zero();
  bool touched = false;
  for (int step = 0; step < 100000; ++step) {
    // The force of the step just taken acts over dt (half before and half after the evaluation).
    dem.step(p);
    const bool touching = dem.contact_stats().wall_contacts > 0;
    const Vec3 f = p.force[0];
    if (touching) {
      impulse += f * s.dt_s;
      r.normal_impulse_abs += std::abs(f.z()) * s.dt_s;
      const double tangential = std::hypot(f.x(), f.y());
      if (std::abs(f.z()) > 0.0) r.worst_cap_ratio = std::max(r.worst_cap_ratio, tangential / (mu * std::abs(f.z())));
    }
    touched |= touching;
    if (touched && !touching) break;
  }
  r.normal_impulse = impulse.z();
  r.tangential_impulse = std::hypot(impulse.x(), impulse.y());
  r.contact_tangential_velocity_after = contact_point_velocity();
  return r;
}

// Grazing impact: the contact slides throughout, so the tangential impulse is mu times the
// integral of |F_n|, and within 2 % of mu times the normal impulse (the dashpot's tensile tail
// just before separation adds to |F_n| but subtracts from the impulse).
TEST(DemCollision, ObliqueSlidingImpactTransfersCoulombImpulse) {
  for (const Spherocylinder& shape : {equivalent_sphere(), paper_particle()}) {
    const double mu = 0.3;
    const ObliqueResult r = oblique_wall_impact(shape, 2.0, 0.2, mu);
    EXPECT_LE(r.worst_cap_ratio, 1.0 + 1e-12);
    EXPECT_LE(r.tangential_impulse, mu * r.normal_impulse_abs * (1 + 1e-9));
    EXPECT_NEAR(r.tangential_impulse / (mu * r.normal_impulse_abs), 1.0, 0.01);
    EXPECT_NEAR(r.tangential_impulse / (mu * r.normal_impulse), 1.0, 0.02);
    // Still sliding forwards when it leaves.
    EXPECT_GT(r.contact_tangential_velocity_after, 0.0);
  }
}

// Steep impact: friction never reaches the cap; the tangential spring stores the impact and
// gives part of it back, so the contact point leaves with reversed tangential velocity.
TEST(DemCollision, ObliqueSteepImpactSticks) {
  for (const Spherocylinder& shape : {equivalent_sphere(), paper_particle()}) {
    const double mu = 0.3;
    const ObliqueResult r = oblique_wall_impact(shape, 0.02, 1.0, mu);
    EXPECT_LT(r.worst_cap_ratio, 1.0);
    EXPECT_LT(r.tangential_impulse, mu * r.normal_impulse);
    EXPECT_LT(r.contact_tangential_velocity_after, 0.0);
  }
}

// Between the two regimes the cap is reached for part of the contact; the impulse bound holds
// throughout the sweep.
TEST(DemCollision, TangentialImpulseNeverExceedsCoulombBound) {
  const double mu = 0.3;
  for (double vt = 0.01; vt < 3.0; vt *= 1.5) {
    const ObliqueResult r = oblique_wall_impact(paper_particle(), vt, 0.5, mu);
    EXPECT_LE(r.worst_cap_ratio, 1.0 + 1e-12) << vt;
    EXPECT_LE(r.tangential_impulse, mu * r.normal_impulse_abs * (1 + 1e-9)) << vt;
    EXPECT_LE(r.tangential_impulse, mu * r.normal_impulse * 1.02) << vt;
  }
}

}  // namespace
}  // namespace fluidbed
