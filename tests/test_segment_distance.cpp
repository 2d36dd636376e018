#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "fluidbed/dem/segment_distance.hpp"

namespace fluidbed {
namespace {

// Reference: for a fixed t1 the best t2 is the clamped projection (exact), and the remaining
// function of t1 is convex, so golden-section search on t1 finds the global minimum.
double brute_force_distance_sq(const Vec3& c1, const Vec3& u1, double h1, const Vec3& c2,
                               const Vec3& u2, double h2) {
  auto best_for = [&](double t1) {
    const Vec3 p1 = c1 + t1 * u1;
    const double t2 = std::clamp((p1 - c2).dot(u2), -h2, h2);
    return (c2 + t2 * u2 - p1).squaredNorm();
  };
  double a = -h1, b = h1;
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double x1 = b - g * (b - a), x2 = a + g * (b - a);
  double f1 = best_for(x1), f2 = best_for(x2);
  for (int it = 0; it < 200 && b - a > 1e-15 * h1; ++it) {
    if (f1 < f2) { b = x2; x2 = x1; f2 = f1; x1 = b - g * (b - a); f1 = best_for(x1); }
    else { a = x1; x1 = x2; f1 = f2; x2 = a + g * (b - a); f2 = best_for(x2); }
  }
  return std::min({best_for(a), best_for(b), f1, f2, best_for(-h1), best_for(h1)});
}

Vec3 random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Vec3 v(n(rng), n(rng), n(rng));
  return v.normalized();
}

Vec3 rotate_by_small_angle(const Vec3& u, double angle, std::mt19937_64& rng) {
  Vec3 side = u.cross(random_unit(rng)).normalized();
  return (std::cos(angle) * u + std::sin(angle) * side).normalized();
}

struct Case {
  Vec3 c1, u1, c2, u2;
  double h1, h2;
};

void expect_matches_brute_force(const Case& c, double tolerance_m, const char* kind, int index) {
  const auto cp = segment_closest_points(c.c1, c.u1, c.h1, c.c2, c.u2, c.h2);
  ASSERT_LE(std::abs(cp.t1), c.h1 * (1 + 1e-14)) << kind << " " << index;
  ASSERT_LE(std::abs(cp.t2), c.h2 * (1 + 1e-14)) << kind << " " << index;
  // The reported points must realise the reported distance.
  const Vec3 p1 = c.c1 + cp.t1 * c.u1, p2 = c.c2 + cp.t2 * c.u2;
  ASSERT_NEAR((p2 - p1).squaredNorm(), cp.distance_squared, 1e-18) << kind << " " << index;
  const double reference = std::sqrt(brute_force_distance_sq(c.c1, c.u1, c.h1, c.c2, c.u2, c.h2));
  ASSERT_NEAR(std::sqrt(cp.distance_squared), reference, tolerance_m) << kind << " " << index;
}

// 10^5 random pairs of paper-sized shafts (L = 9 mm) in a 20 mm cube: distances to 1e-12 m.
TEST(SegmentDistance, RandomPairsMatchBruteForce) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> pos(-0.01, 0.01), half(0.0, 0.006);
  for (int k = 0; k < 100000; ++k) {
    Case c{Vec3(pos(rng), pos(rng), pos(rng)), random_unit(rng), Vec3(pos(rng), pos(rng), pos(rng)),
           random_unit(rng), half(rng), half(rng)};
    expect_matches_brute_force(c, 1e-12, "random", k);
  }
}

// Exactly parallel and antiparallel shafts, side by side, overlapping or end to end.
TEST(SegmentDistance, ParallelShaftsMatchBruteForceAndPickTheOverlapMiddle) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> pos(-0.01, 0.01), shift(-0.012, 0.012);
  for (int k = 0; k < 20000; ++k) {
    const Vec3 u = random_unit(rng);
    const Vec3 c1(pos(rng), pos(rng), pos(rng));
    const Vec3 offset = u.cross(random_unit(rng)).normalized() * 0.003 * (k % 7) / 6.0;
    const double along = shift(rng);
    const Vec3 c2 = c1 + along * u + offset;
    const Case c{c1, u, c2, (k % 2 ? -1.0 : 1.0) * u, 0.0045, 0.0045};
    expect_matches_brute_force(c, 1e-12, "parallel", k);
    const auto cp = segment_closest_points(c.c1, c.u1, c.h1, c.c2, c.u2, c.h2);
    if (std::abs(along) < 0.009) {
      // Overlapping along the axis: the middle of [max(-h, a - h), min(h, a + h)] is a / 2.
      EXPECT_NEAR(cp.t1, 0.5 * along, 1e-12) << k;
    }
  }
}

// Angles from 1e-9 to 1e-2 rad: below the parallel threshold the distance may exceed the true
// minimum by at most overlap length * angle (documented in segment_distance.hpp).
TEST(SegmentDistance, NearlyParallelShaftsStayAccurateAndContinuous) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> pos(-0.01, 0.01), shift(-0.008, 0.008), log_angle(-9, -2);
  for (int k = 0; k < 20000; ++k) {
    const Vec3 u1 = random_unit(rng);
    const double angle = std::pow(10.0, log_angle(rng));
    const Vec3 u2 = rotate_by_small_angle(u1, angle, rng);
    const Vec3 c1(pos(rng), pos(rng), pos(rng));
    const Vec3 c2 = c1 + shift(rng) * u1 + u1.cross(random_unit(rng)).normalized() * 0.002;
    const double tolerance = 1e-12 + (angle < 1.5e-4 ? 0.009 * angle : 0.0);
    expect_matches_brute_force(Case{c1, u1, c2, u2, 0.0045, 0.0045}, tolerance, "near-parallel", k);
  }
}

// Crossing shafts touch: distance 0 at the crossing point.
TEST(SegmentDistance, CrossingShaftsHaveZeroDistanceAtTheCrossing) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> param(-0.004, 0.004);
  for (int k = 0; k < 20000; ++k) {
    const Vec3 u1 = random_unit(rng), u2 = random_unit(rng);
    const double t1 = param(rng), t2 = param(rng);
    const Vec3 crossing(0.001, -0.002, 0.003);
    const Vec3 c1 = crossing - t1 * u1, c2 = crossing - t2 * u2;
    const auto cp = segment_closest_points(c1, u1, 0.0045, c2, u2, 0.0045);
    // Round-off of nearly parallel crossings reaches ~1e-15 m; 1e-13 m is 3e-11 of the width.
    ASSERT_LT(std::sqrt(cp.distance_squared), 1e-13) << k;
    if (std::abs(u1.dot(u2)) < 0.999) {
      EXPECT_NEAR(cp.t1, t1, 1e-12) << k;
      EXPECT_NEAR(cp.t2, t2, 1e-12) << k;
    }
  }
}

// Collinear, end to end: the closest points are the facing ends.
TEST(SegmentDistance, EndToEndCollinearShafts) {
  const Vec3 u = Vec3(1, 2, 3).normalized();
  for (double gap : {0.0, 1e-6, 1e-3}) {
    const Vec3 c2 = (0.009 + gap) * u;
    for (double sign : {1.0, -1.0}) {
      const auto cp = segment_closest_points(Vec3::Zero(), u, 0.0045, c2, sign * u, 0.0045);
      EXPECT_NEAR(std::sqrt(cp.distance_squared), gap, 1e-15);
      EXPECT_NEAR(cp.t1, 0.0045, 1e-15);
      EXPECT_NEAR(cp.t2, -0.0045 * sign, 1e-15);
    }
  }
}

// Spheres are segments of zero length: centre distance.
TEST(SegmentDistance, ZeroLengthSegmentsAreSpheres) {
  const auto cp = segment_closest_points(Vec3(0, 0, 0), Vec3::UnitX(), 0.0, Vec3(0.003, 0.004, 0),
                                         Vec3::UnitY(), 0.0);
  EXPECT_NEAR(std::sqrt(cp.distance_squared), 0.005, 1e-15);
}

}  // namespace
}  // namespace fluidbed
