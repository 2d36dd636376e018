#pragma once
// XDMF 3 description of a run's HDF5 snapshots, so that ParaView opens the run as a time series:
// the cell-centred gas fields on the grid (3DCoRectMesh) and the particles as points (Polyvertex)
// carrying velocity, orientation (axis and quaternion) and id. The XML only points into the
// snapshot files; nothing is copied. Layout: docs/output.md ("Viewers").
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace fluidbed {

// What one snapshot holds, as far as the XDMF needs it.
struct XdmfFrame {
  std::string file;  // as written into the XML: relative to the XDMF file's folder
  double time_s = 0.0;
  std::int64_t step = 0;
  bool has_gas = false;
  int nx = 0, ny = 0, nz = 0;
  double dx_m = 0.0, dy_m = 0.0, dz_m = 0.0;
  std::uint64_t particles = 0;  // 0: no /particles group
  std::vector<std::string> particle_vectors;  // (N, 3) datasets present under /particles
};

// Reads the dimensions from the snapshot; file is written relative to xdmf_dir.
XdmfFrame describe_snapshot(const std::filesystem::path& snapshot, const std::filesystem::path& xdmf_dir);

std::string xdmf_text(const std::vector<XdmfFrame>& frames);
void write_xdmf(const std::filesystem::path& file, const std::vector<XdmfFrame>& frames);  // atomically

// initial.h5, then the time loop's snapshots and final.h5 (see run_snapshot_series).
std::vector<XdmfFrame> run_xdmf_frames(const std::filesystem::path& run_dir);

inline constexpr const char* kRunXdmfName = "run.xdmf";

}  // namespace fluidbed
