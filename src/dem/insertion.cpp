#include "fluidbed/dem/insertion.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "fluidbed/core/cell_bins.hpp"
#include "fluidbed/dem/segment_distance.hpp"

namespace fluidbed {

std::uint64_t RandomStream::next() {
  std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

double RandomStream::uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

double RandomStream::normal() {
  constexpr double kTwoPi = 6.283185307179586;
  const double u1 = 1.0 - uniform();  // (0, 1]: log stays finite
  const double u2 = uniform();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(kTwoPi * u2);
}

Vec3 RandomStream::unit_vector() {
  for (;;) {
    const Vec3 v(normal(), normal(), normal());
    const double n = v.norm();
    if (n > 1e-12) return v / n;
  }
}

ParticleState insert_random_particles(const InsertionSettings& config, const Spherocylinder& shape) {
  const std::size_t count = static_cast<std::size_t>(config.count);
  const double half = 0.5 * shape.shaft_length_m;
  const double radius = shape.radius_m;
  const double contact_sq = 4.0 * radius * radius;
  const Vec3 lo = config.region_min, hi = config.region_max;

  // Cells as large as the interaction range, filled as particles are placed.
  const CellBins bins = CellBins::with_min_edge(lo, hi - lo, shape.shaft_length_m + 2.0 * radius);
  std::vector<std::vector<int>> placed_in_cell(bins.count());

  ParticleState p;
  p.resize(count);
  RandomStream rng(config.seed);
  std::size_t placed = 0;
  for (; placed < count; ++placed) {
    bool done = false;
    for (long long attempt = 0; attempt < config.max_attempts_per_particle && !done; ++attempt) {
      const Vec3 axis = rng.unit_vector();
      Vec3 centre;
      bool fits = true;
      for (int a = 0; a < 3; ++a) {
        // Both shaft ends must be a radius inside the region.
        const double reach = std::abs(axis[a]) * half + radius;
        const double span = hi[a] - lo[a] - 2.0 * reach;
        if (span < 0.0) { fits = false; break; }
        centre[a] = lo[a] + reach + span * rng.uniform();
      }
      if (!fits) continue;
      bool free = true;
      bins.for_each_cell_around(centre, [&](std::size_t c) {
        for (int j : placed_in_cell[c]) {
          if (!free) return;
          const auto cp = segment_closest_points(centre, axis, half, p.position[j], p.axis(j), half);
          if (cp.distance_squared <= contact_sq) free = false;
        }
      });
      if (!free) continue;
      p.id[placed] = static_cast<std::int64_t>(placed);
      p.position[placed] = centre;
      p.orientation[placed] = orientation_from_axis(axis);
      placed_in_cell[bins.cell_of(centre)].push_back(static_cast<int>(placed));
      done = true;
    }
    if (!done) {
      throw std::runtime_error(
          "particles.initial: placed only " + std::to_string(placed) + " of " + std::to_string(count) +
          " particles without overlap (" + std::to_string(config.max_attempts_per_particle) +
          " attempts for the next one); enlarge particles.initial.region or lower count");
    }
  }
  return p;
}

}  // namespace fluidbed
