#pragma once
// Insertion: particles at random non-overlapping positions and uniformly random orientations
// inside a region, at rest. Reproducible from the seed on any platform (own generator, no
// implementation-defined std distributions).
#include <cstdint>

#include "fluidbed/config.hpp"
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

// Throws std::runtime_error when the region cannot take the particles.
ParticleState insert_random_particles(const GenerateConfig& config, const Spherocylinder& shape);

}  // namespace fluidbed
