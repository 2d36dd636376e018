#pragma once
// HDF5 snapshots: particle arrays, the shape and run metadata (layout: docs/output.md).
// Written atomically; read back with validation of every dataset's shape and values.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "fluidbed/dem/particle_state.hpp"
#include "fluidbed/core/shape.hpp"

namespace fluidbed {

inline constexpr const char* kSnapshotFormat = "fluidbed-snapshot";
inline constexpr int kSnapshotFormatVersion = 1;

struct SnapshotMetadata {
  double time_s = 0.0;
  std::int64_t step = 0;
  std::string config_json;  // the full config of the run that wrote it
};

class GasSolver;

// What a snapshot holds; absent parts are left out of the file.
struct SnapshotContent {
  const ParticleState* particles = nullptr;  // with shape; nullptr in gas-only runs
  const Spherocylinder* shape = nullptr;
  const std::vector<Vec3>* hydrodynamic_force = nullptr;  // N per particle (drag + lift + pressure)
  const GasSolver* gas = nullptr;                          // gas fields in group /gas
};

void write_snapshot(const std::filesystem::path& file, const SnapshotContent& content, const SnapshotMetadata& metadata);
inline void write_snapshot(const std::filesystem::path& file, const ParticleState& particles,
                           const Spherocylinder& shape, const SnapshotMetadata& metadata) {
  write_snapshot(file, SnapshotContent{&particles, &shape, nullptr, nullptr}, metadata);
}

struct Snapshot {
  ParticleState particles;
  Spherocylinder shape;
  SnapshotMetadata metadata;
};

// Throws std::runtime_error naming the file and the problem.
Snapshot read_snapshot(const std::filesystem::path& file);

}  // namespace fluidbed
