#pragma once
// Fine search: shortest distance between two shaft segments (Vega & Lago 1994), as used for
// spherocylinder DEM by Pournin et al. (2005). Segment k is centre_k + t u_k, t in [-half_k, half_k].
// Inline: it runs once per listed pair per step, and a call boundary costs as much as the maths.
#include <algorithm>

#include "fluidbed/core/vec.hpp"

namespace fluidbed {

struct SegmentClosestPoints {
  double t1 = 0.0;  // parameter of the closest point on segment 1
  double t2 = 0.0;  // ... on segment 2
  double distance_squared = 0.0;
};

// Shafts closer than this to parallel (1 - (u1.u2)^2 below it, i.e. under about 1e-4 rad) are
// treated as parallel: the contact point is then the middle of the overlapping part, so it does
// not jump from one end to the other as the angle changes sign. The distance this reports is then
// larger than the true minimum by at most overlap_length * angle (< 1e-4 of the shaft length).
inline constexpr double kParallelThreshold = 1e-8;

// The algorithm on plain numbers, without branches (selects), so that the fine search over a
// batch of pairs vectorises; segment_closest_points below is the same code for one pair.
// r12 = centre2 - centre1.
__attribute__((always_inline)) inline void shaft_closest_points(double r12x, double r12y, double r12z, double u1x,
                                                                double u1y, double u1z, double half1, double u2x,
                                                                double u2y, double u2z, double half2, double& t1_out,
                                                                double& t2_out, double& distance_squared) {
  // clamp without std::clamp's reference returns, which keep GCC from vectorising selects.
  auto clamp = [](double v, double lo, double hi) { return v < lo ? lo : (hi < v ? hi : v); };
  const double proj1 = r12x * u1x + r12y * u1y + r12z * u1z;     // where segment 2's centre projects on line 1
  const double proj2 = -(r12x * u2x + r12y * u2y + r12z * u2z);  // where segment 1's centre projects on line 2
  const double cos12 = u1x * u2x + u1y * u2y + u1z * u2z;
  const double sin2 = 1.0 - cos12 * cos12;
  // Parallel: segment 2 covers [proj1 - half2, proj1 + half2] along line 1; take the middle of the
  // overlap with [-half1, half1], or the nearer end when they do not overlap.
  const double lo = std::max(-half1, proj1 - half2);
  const double hi = std::min(half1, proj1 + half2);
  const double t1_parallel = lo <= hi ? 0.5 * (lo + hi) : (proj1 > 0.0 ? half1 : -half1);
  // Otherwise the minimum of the two lines, clamped to segment 1 (the division is harmless in the
  // lanes where it is not taken).
  const bool parallel = sin2 < kParallelThreshold;
  const double t1_lines = clamp((proj1 + cos12 * proj2) / (parallel ? 1.0 : sin2), -half1, half1);
  double t1 = parallel ? t1_parallel : t1_lines;
  // Then the best point of segment 2 for that t1, and the best point of segment 1 for that: the
  // distance is convex in (t1, t2), so these two clamped projections reach the constrained
  // minimum (Ericson, Real-Time Collision Detection, 5.1.9) without branches that mispredict.
  const double t2 = clamp(t1 * cos12 + proj2, -half2, half2);
  t1 = clamp(t2 * cos12 + proj1, -half1, half1);
  const double dx = (r12x + t2 * u2x) - t1 * u1x;
  const double dy = (r12y + t2 * u2y) - t1 * u1y;
  const double dz = (r12z + t2 * u2z) - t1 * u1z;
  t1_out = t1;
  t2_out = t2;
  distance_squared = dx * dx + dy * dy + dz * dz;
}

inline SegmentClosestPoints segment_closest_points(const Vec3& centre1, const Vec3& u1, double half1,
                                                   const Vec3& centre2, const Vec3& u2, double half2) {
  const Vec3 r12 = centre2 - centre1;
  SegmentClosestPoints out;
  shaft_closest_points(r12.x(), r12.y(), r12.z(), u1.x(), u1.y(), u1.z(), half1, u2.x(), u2.y(), u2.z(), half2, out.t1,
                       out.t2, out.distance_squared);
  return out;
}

}  // namespace fluidbed
