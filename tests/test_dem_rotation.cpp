#include <gtest/gtest.h>

#include <cmath>

#include "dem_test_support.hpp"
#include "fluidbed/dem/dem_solver.hpp"
#include "fluidbed/dem/integrator.hpp"

namespace fluidbed {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A free spherocylinder (symmetric top, I_axial != I_across) spinning about a tilted axis,
// stepped through the full DEM step with no contacts and no gravity.
TEST(DemRotation, TorqueFreeTopConservesEnergyAndAngularMomentumAndPrecessesAtTheAnalyticRate) {
  const Spherocylinder shape = testing::paper_particle();
  DemSettings s = testing::free_space_settings(shape, Vec3(0.1, 0.1, 0.1));
  ParticleState p = testing::particles({{Vec3(0.05, 0.05, 0.05), Vec3(1, 0.2, 0.7).normalized()}});
  // omega of 300 rad/s mostly across the axis, some along it: a tumbling, spinning rod.
  const Vec3 omega0 = Vec3(40, -280, 90);
  p.angular_momentum[0] = angular_momentum_from_velocity(omega0, p.axis(0), shape);
  DemSolver dem(s);
  dem.initialize(p);

  const Vec3 L0 = p.angular_momentum[0];
  const double energy0 = rotational_kinetic_energy(p, shape);
  const Vec3 l_hat = L0.normalized();
  // The axis keeps a fixed angle to L and circles it; track the swept angle of its projection.
  auto projected_axis = [&]() { Vec3 u = p.axis(0); return (u - u.dot(l_hat) * l_hat).eval(); };
  const double cone_cos = p.axis(0).dot(l_hat);
  Vec3 previous = projected_axis();
  double swept = 0.0;
  double worst_energy_drift = 0.0, worst_l_drift = 0.0, worst_cone_drift = 0.0;
  const int steps = 100000;
  for (int k = 0; k < steps; ++k) {
    dem.step(p);
    const Vec3 now = projected_axis();
    swept += std::atan2(previous.cross(now).dot(l_hat), previous.dot(now));
    previous = now;
    worst_energy_drift = std::max(worst_energy_drift, std::abs(rotational_kinetic_energy(p, shape) / energy0 - 1.0));
    worst_l_drift = std::max(worst_l_drift, (p.angular_momentum[0] - L0).norm() / L0.norm());
    worst_cone_drift = std::max(worst_cone_drift, std::abs(p.axis(0).dot(l_hat) - cone_cos));
  }
  EXPECT_LT(worst_energy_drift, 1e-6);
  EXPECT_LT(worst_l_drift, 1e-6);
  EXPECT_LT(worst_cone_drift, 1e-6);
  const double expected_rate = L0.norm() / shape.inertia_across();
  const double measured_rate = swept / (steps * s.dt_s);
  EXPECT_NEAR(measured_rate / expected_rate, 1.0, 1e-6);
  EXPECT_GT(swept, 2 * kPi);  // it went round more than once: the rate is not a trivial fit
  EXPECT_TRUE(p.position[0].isApprox(Vec3(0.05, 0.05, 0.05)));  // no force: the centre stays
}

// The exact flow composes: many small steps land where one big step does.
TEST(DemRotation, FreeRotationIsExactForAnyStep) {
  const Spherocylinder shape = testing::paper_particle();
  const Quat q0 = orientation_from_axis(Vec3(0.3, -0.5, 0.8));
  const Vec3 L = angular_momentum_from_velocity(Vec3(10, 200, -50), q0 * Vec3::UnitZ(), shape);
  Quat fine = q0;
  for (int k = 0; k < 1000; ++k) fine = free_rotation(fine, L, shape, 1e-6);
  const Quat coarse = free_rotation(q0, L, shape, 1e-3);
  EXPECT_LT(fine.angularDistance(coarse), 1e-10);
}

}  // namespace
}  // namespace fluidbed
