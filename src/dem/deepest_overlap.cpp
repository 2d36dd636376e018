#include "fluidbed/dem/deepest_overlap.hpp"

#include <algorithm>
#include <cmath>

#include "fluidbed/core/cell_bins.hpp"
#include "fluidbed/dem/segment_distance.hpp"

namespace fluidbed {

std::optional<PairOverlap> deepest_pair_overlap(const ParticleState& p, const Spherocylinder& shape, const Vec3& box) {
  const std::size_t n = p.size();
  const double half = 0.5 * shape.shaft_length_m;
  const double range = 2.0 * shape.radius_m;
  const double edge = shape.shaft_length_m + range;  // centres of touching particles are closer
  // Enough cells to keep the search linear, but never more than a few per particle (a huge box
  // with a handful of particles must not allocate a huge grid).
  int cells[3];
  for (int a = 0; a < 3; ++a) cells[a] = std::clamp(static_cast<int>(box[a] / edge), 1, 1024);
  const double limit = std::max<double>(8.0 * static_cast<double>(n), 1.0);
  while (static_cast<double>(cells[0]) * cells[1] * cells[2] > limit) {
    int* largest = std::max_element(cells, cells + 3);
    *largest = std::max(1, *largest / 2);
  }
  const CellBins bins(Vec3::Zero(), box, cells);
  BinnedPoints binned;
  binned.sort(bins, p.position);
  auto finite = [](const Vec3& v) { return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z()); };
  std::optional<PairOverlap> best;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& xi = p.position[i];
    if (!finite(xi)) continue;
    const Vec3 ui = p.axis(i);
    binned.for_each_near(bins, xi, [&](int jj) {
      const std::size_t j = static_cast<std::size_t>(jj);
      if (j <= i || !finite(p.position[j])) return;
      if ((p.position[j] - xi).squaredNorm() >= edge * edge) return;
      const auto cp = segment_closest_points(xi, ui, half, p.position[j], p.axis(j), half);
      const double overlap = range - std::sqrt(cp.distance_squared);
      if (overlap > 0.0 && (!best || overlap > best->overlap_m)) best = PairOverlap{i, j, overlap};
    });
  }
  return best;
}

}  // namespace fluidbed
