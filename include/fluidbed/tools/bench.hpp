#pragma once
// `fluidbed bench`: the whole performance table of docs/performance.md from one command. Every
// case is a real `fluidbed run` of a generated config in a child process (so its peak memory is
// its own), timed by the run's own stage clocks (summary.json).
#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

#include "fluidbed/dem/particle_state.hpp"

namespace fluidbed {

struct BenchOptions {
  std::filesystem::path base_config = "configs/paper_zastawny_difelice.json";  // the paper case
  std::filesystem::path bed_file = "runs/paper_bed/initial.h5";                 // its settled bed
  std::filesystem::path output_dir = "runs/bench";
  std::vector<int> threads{1, 2};
  std::vector<int> tiles{1, 2, 4};  // copies of the bed per axis: 8k, 64k, 512k particles
  double paper_time_s = 0.2;        // simulated time of the paper-case timing
  double dem_time_s = 0.005;        // of the settled-bed DEM timing
  double gas_time_s = 0.05;         // of the empty-column gas timing
  double busy_paper_time_s = 0.02;  // of the paper case beside one busy process; 0: not run
  std::filesystem::path peers_script;  // benchmarks/peers/run_peers.sh; empty: no peers
};

class BenchError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The settled bed repeated `tiles` times along each axis, each copy shifted by its box plus a gap
// (so copies never overlap), in a box of `tiles` times the size: a bed of the same structure and
// contact density, tiles^3 times larger. Returns the new box in box_m.
ParticleState tile_bed(const ParticleState& bed, const Spherocylinder& shape, Vec3& box_m, int tiles);

// Runs every case, prints the table to `out` and writes bench.json and bench.md to the output dir.
void run_benchmarks(const BenchOptions& options, std::ostream& out);

}  // namespace fluidbed
