// DEM kernels: the segment distance and one full DEM step on the settled paper bed.
// The bed comes from `fluidbed run configs/paper_bed.json` (runs/paper_bed/initial.h5), or the
// file named by FLUIDBED_BED.
#include <benchmark/benchmark.h>
#include <omp.h>

#include <cstdlib>
#include <filesystem>

#include "fluidbed/dem/dem_solver.hpp"
#include "fluidbed/dem/insertion.hpp"
#include "fluidbed/dem/segment_distance.hpp"
#include "fluidbed/io/snapshot.hpp"

namespace {

using namespace fluidbed;

void BM_SegmentDistance(benchmark::State& state) {
  RandomStream rng(1);
  constexpr int kPairs = 4096;
  std::vector<Vec3> c1(kPairs), u1(kPairs), c2(kPairs), u2(kPairs);
  for (int k = 0; k < kPairs; ++k) {
    c1[k] = 0.01 * Vec3(rng.uniform(), rng.uniform(), rng.uniform());
    c2[k] = 0.01 * Vec3(rng.uniform(), rng.uniform(), rng.uniform());
    u1[k] = rng.unit_vector();
    u2[k] = rng.unit_vector();
  }
  for (auto _ : state) {
    double sum = 0.0;
    for (int k = 0; k < kPairs; ++k) sum += segment_closest_points(c1[k], u1[k], 0.0045, c2[k], u2[k], 0.0045).distance_squared;
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(state.iterations() * kPairs);
}
BENCHMARK(BM_SegmentDistance);

std::filesystem::path bed_file() {
  const char* env = std::getenv("FLUIDBED_BED");
  return env ? std::filesystem::path(env) : std::filesystem::path("runs/paper_bed/initial.h5");
}

// One DEM step (dt 1e-5 s) of the settled 8000-rod paper bed; arg = OpenMP threads.
void BM_DemStepPaperBed(benchmark::State& state) {
  const auto file = bed_file();
  if (!std::filesystem::exists(file)) {
    state.SkipWithError("no settled bed: run `build/fluidbed run configs/paper_bed.json` first or set FLUIDBED_BED");
    return;
  }
  omp_set_num_threads(static_cast<int>(state.range(0)));
  const Snapshot bed = read_snapshot(file);
  DemSettings s;
  s.box_m = Vec3(0.1, 0.1, 1.0);
  s.gravity_m_s2 = Vec3(0, 0, -9.81);
  s.shape = bed.shape;
  s.dt_s = 1e-5;
  s.skin_m = 0.5 * bed.shape.width();
  ParticleState p = bed.particles;
  DemSolver dem(s);
  dem.initialize(p);
  for (auto _ : state) dem.step(p);
  state.counters["particles"] = static_cast<double>(p.size());
  state.counters["pairs"] = static_cast<double>(dem.neighbor_list().pair_count());
  state.counters["contacts"] = static_cast<double>(dem.contact_stats().particle_contacts);
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(p.size()));
}
BENCHMARK(BM_DemStepPaperBed)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
