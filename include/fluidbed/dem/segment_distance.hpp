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

inline SegmentClosestPoints segment_closest_points(const Vec3& centre1, const Vec3& u1, double half1,
                                                   const Vec3& centre2, const Vec3& u2, double half2) {
  const Vec3 r12 = centre2 - centre1;
  const double proj1 = r12.dot(u1);   // where segment 2's centre projects on line 1
  const double proj2 = -r12.dot(u2);  // where segment 1's centre projects on line 2
  const double cos12 = u1.dot(u2);
  const double sin2 = 1.0 - cos12 * cos12;

  double t1;
  if (sin2 < kParallelThreshold) {
    // Segment 2 covers [proj1 - half2, proj1 + half2] along line 1: take the middle of the overlap
    // with [-half1, half1], or the nearer end when they do not overlap.
    const double lo = std::max(-half1, proj1 - half2);
    const double hi = std::min(half1, proj1 + half2);
    t1 = lo <= hi ? 0.5 * (lo + hi) : (proj1 > 0.0 ? half1 : -half1);
  } else {
    // Minimum of the two lines, clamped to segment 1.
    t1 = std::clamp((proj1 + cos12 * proj2) / sin2, -half1, half1);
  }
  // Then the best point of segment 2 for that t1, and the best point of segment 1 for that: the
  // distance is convex in (t1, t2), so these two clamped projections reach the constrained
  // minimum (Ericson, Real-Time Collision Detection, 5.1.9) without branches that mispredict.
  const double t2 = std::clamp(t1 * cos12 + proj2, -half2, half2);
  t1 = std::clamp(t2 * cos12 + proj1, -half1, half1);
  SegmentClosestPoints out;
  out.t1 = t1;
  out.t2 = t2;
  out.distance_squared = (r12 + t2 * u2 - t1 * u1).squaredNorm();
  return out;
}

}  // namespace fluidbed
