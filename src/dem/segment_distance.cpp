#include "fluidbed/dem/segment_distance.hpp"

#include <algorithm>
#include <cmath>

namespace fluidbed {

namespace {
inline double clamp_abs(double x, double half) { return std::clamp(x, -half, half); }
}  // namespace

SegmentClosestPoints segment_closest_points(const Vec3& centre1, const Vec3& u1, double half1,
                                            const Vec3& centre2, const Vec3& u2, double half2) {
  const Vec3 r12 = centre2 - centre1;
  const double proj1 = r12.dot(u1);   // where segment 2's centre projects on line 1
  const double proj2 = -r12.dot(u2);  // where segment 1's centre projects on line 2
  const double cos12 = u1.dot(u2);
  const double sin2 = 1.0 - cos12 * cos12;

  double t1, t2;
  if (sin2 < kParallelThreshold) {
    // Segment 2 covers [proj1 - half2, proj1 + half2] along line 1: take the middle of the overlap
    // with [-half1, half1], or the nearer end when they do not overlap.
    const double lo = std::max(-half1, proj1 - half2);
    const double hi = std::min(half1, proj1 + half2);
    t1 = lo <= hi ? 0.5 * (lo + hi) : (proj1 > 0.0 ? half1 : -half1);
    t2 = clamp_abs(t1 * cos12 + proj2, half2);
  } else {
    // Unconstrained minimum of the two lines; when outside the segments, the constrained minimum
    // lies on the edge of the parameter square that the more-violating parameter points at.
    t1 = (proj1 + cos12 * proj2) / sin2;
    t2 = (proj2 + cos12 * proj1) / sin2;
    const double excess1 = std::abs(t1) - half1;
    const double excess2 = std::abs(t2) - half2;
    if (excess1 > 0.0 || excess2 > 0.0) {
      if (excess1 > excess2) {
        t1 = std::copysign(half1, t1);
        t2 = clamp_abs(t1 * cos12 + proj2, half2);
      } else {
        t2 = std::copysign(half2, t2);
        t1 = clamp_abs(t2 * cos12 + proj1, half1);
      }
    }
  }
  SegmentClosestPoints out;
  out.t1 = t1;
  out.t2 = t2;
  out.distance_squared = (r12 + t2 * u2 - t1 * u1).squaredNorm();
  return out;
}

}  // namespace fluidbed
