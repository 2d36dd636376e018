// Time per gas (CFD) step, PISO with 2 correctors, on the paper's column (0.1 x 0.1 x 1.0 m,
// dt 1e-4 s, U = 1.95 m/s) at 1x, 2x and 4x the paper's resolution, 1 and 2 OpenMP threads.
//   ./build/fluidbed_bench --benchmark_filter=Gas --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
// Arguments: cells across (10 = paper grid, nz = 10 n), threads, case (0 = empty column,
// 1 = bed-like: a 0.15 m bed of eps ~ 0.45 with Ergun-sized drag that moves every step),
// momentum predictor (1 = on, the default; 0 = off).
#include <benchmark/benchmark.h>
#include <omp.h>

#include <cmath>

#include "fluidbed/cfd/gas_solver.hpp"

using namespace fluidbed;

namespace {

void fill_bed(const MacGrid& g, double t, std::vector<double>& eps, std::vector<double>& beta) {
  const double d_p = 0.003, mu = 1.8e-5, rho = 1.2, U = 1.95;
  for (int k = 0; k < g.nz; ++k)
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) {
        const Vec3 x = g.cell_centre(i, j, k);
        const std::size_t c = g.cell(i, j, k);
        const double bed = x.z() < 0.15 + 0.01 * std::sin(60.0 * x.x() + 20.0 * t) ? 1.0 : 0.0;
        const double e = bed > 0 ? 0.45 + 0.08 * std::sin(90.0 * x.x() + 70.0 * x.y() + 40.0 * x.z() + 30.0 * t) : 1.0;
        eps[c] = e;
        beta[c] = bed > 0 ? 150.0 * mu * (1 - e) * (1 - e) / (e * d_p * d_p) + 1.75 * rho * (1 - e) * U / (e * d_p) : 0.0;
      }
}

void BM_GasStep(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const int threads = static_cast<int>(state.range(1));
  const bool bed = state.range(2) != 0;
  const bool predictor = state.range(3) != 0;
  const int saved_threads = omp_get_max_threads();
  omp_set_num_threads(threads);
  GasConfig c;
  c.enabled = true;
  c.cells = {n, n, 10 * n};
  c.dt_s = 1e-4;
  c.inlet_velocity_m_s = 1.95;
  c.momentum_predictor = predictor;
  GasSolver gas(c, Vec3(0.1, 0.1, 1.0), Vec3(0, 0, -9.81));
  const MacGrid& g = gas.grid();
  std::vector<double> eps(g.cell_count(), 1.0), beta(g.cell_count(), 0.0);
  CellVectorField vp, src;
  vp.resize(g.cell_count());
  src.resize(g.cell_count());
  double t = 0.0;
  if (bed) {
    fill_bed(g, t, eps, beta);
    gas.initialise_void_fraction(eps);  // the bed exists at t = 0: no start-up d eps/dt
  }
  auto advance = [&]() {
    if (bed) {
      fill_bed(g, t, eps, beta);
      gas.set_void_fraction(eps);
      gas.set_particle_coupling(beta, vp, src);
    }
    t += c.dt_s;
    return gas.step();
  };
  for (int s = 0; s < 50; ++s) advance();  // past the start-up transient
  long pressure_iterations = 0, momentum_iterations = 0, steps = 0;
  for (auto _ : state) {
    const GasStepDiagnostics d = advance();
    pressure_iterations += d.pressure_iterations;
    momentum_iterations += d.momentum_iterations;
    ++steps;
  }
  state.counters["p_iters"] = static_cast<double>(pressure_iterations) / static_cast<double>(steps);
  state.counters["mom_iters"] = static_cast<double>(momentum_iterations) / static_cast<double>(steps);
  state.counters["cells"] = static_cast<double>(g.cell_count());
  omp_set_num_threads(saved_threads);
}

}  // namespace

BENCHMARK(BM_GasStep)
    ->ArgNames({"n", "threads", "bed", "predictor"})
    ->ArgsProduct({{10, 20, 40}, {1, 2}, {0, 1}, {1}})
    ->ArgsProduct({{10}, {1, 2}, {0, 1}, {0}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
