#pragma once
// Fine search: shortest distance between two shaft segments (Vega & Lago 1994), as used for
// spherocylinder DEM by Pournin et al. (2005). Segment k is centre_k + t u_k, t in [-half_k, half_k].
#include "fluidbed/vec.hpp"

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

SegmentClosestPoints segment_closest_points(const Vec3& centre1, const Vec3& u1, double half1,
                                            const Vec3& centre2, const Vec3& u2, double half2);

}  // namespace fluidbed
