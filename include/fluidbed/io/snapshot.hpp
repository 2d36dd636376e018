#pragma once
// HDF5 snapshots: particle arrays, the shape and run metadata (layout: docs/output.md).
// Written atomically; read back with validation of every dataset's shape and values.
#include <cstdint>
#include <filesystem>
#include <string>

#include "fluidbed/dem/particle_state.hpp"
#include "fluidbed/shape.hpp"

namespace fluidbed {

inline constexpr const char* kSnapshotFormat = "fluidbed-snapshot";
inline constexpr int kSnapshotFormatVersion = 1;

struct SnapshotMetadata {
  double time_s = 0.0;
  std::int64_t step = 0;
  std::string config_json;  // the full config of the run that wrote it
};

void write_snapshot(const std::filesystem::path& file, const ParticleState& particles,
                    const Spherocylinder& shape, const SnapshotMetadata& metadata);

struct Snapshot {
  ParticleState particles;
  Spherocylinder shape;
  SnapshotMetadata metadata;
};

// Throws std::runtime_error naming the file and the problem.
Snapshot read_snapshot(const std::filesystem::path& file);

}  // namespace fluidbed
