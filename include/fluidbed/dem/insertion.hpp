#pragma once
// Insertion: particles at random non-overlapping positions and uniformly random orientations
// inside a region, at rest. Reproducible from the seed on any platform (own generator, no
// implementation-defined std distributions).
#include <cstdint>

#include "fluidbed/core/vec.hpp"
#include "fluidbed/dem/particle_state.hpp"

namespace fluidbed {

// SplitMix64: small, fast, and the same sequence everywhere.
class RandomStream {
 public:
  explicit RandomStream(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next();
  double uniform();  // [0, 1)
  double normal();   // standard normal (Box-Muller)
  Vec3 unit_vector();

 private:
  std::uint64_t state_;
};

// Where and how many (particles.initial with type "generate" in a config).
struct InsertionSettings {
  long long count = 0;
  Vec3 region_min = Vec3::Zero();
  Vec3 region_max = Vec3::Zero();
  std::uint64_t seed = 1;
  long long max_attempts_per_particle = 10000;
};

// Throws std::runtime_error when the region cannot take the particles.
ParticleState insert_random_particles(const InsertionSettings& config, const Spherocylinder& shape);

}  // namespace fluidbed
