#pragma once
// The state of a run between two outer steps: the particles and the solvers that advance them.
// Built from the config, started from an initial state or restored from a checkpoint, advanced
// by coupled_step.hpp, written by io/ (snapshots, checkpoints).
#include <cstdint>
#include <optional>
#include <string>

#include "fluidbed/cfd/gas_solver.hpp"
#include "fluidbed/coupling/fluid_particle_coupling.hpp"
#include "fluidbed/dem/dem_solver.hpp"
#include "fluidbed/dem/particle_state.hpp"
#include "fluidbed/io/checkpoint.hpp"
#include "fluidbed/io/snapshot.hpp"
#include "fluidbed/record/time_series.hpp"
#include "fluidbed/run/config.hpp"

namespace fluidbed {

// What a config describes: particles alone (the outer step is a DEM step), gas alone (a CFD
// step), or both, coupled (a CFD step with its DEM substeps).
enum class RunKind { Particles, Gas, Coupled };
RunKind run_kind(const Config& config);

class RunState {
 public:
  // The solvers of the config, not yet started.
  explicit RunState(const Config& config);

  // t = 0 from these particles (ignored without particles): DEM lists and forces, and the gas's
  // eps_f from the particles (1 without them) with plug flow.
  void start(ParticleState particles);
  // The state a checkpoint holds; throws RunError naming the file if it does not fit.
  void restore(const Checkpoint& checkpoint, const std::string& file);
  Checkpoint checkpoint() const;
  SnapshotContent snapshot_content() const;
  // The values of a timeseries.csv row now (time_s left at 0).
  TimeSeriesRow series_row();

  RunKind kind;
  Spherocylinder shape;
  ParticleState particles;  // empty in gas-only runs
  DemSolver dem;
  std::optional<GasSolver> gas;                   // kinds Gas and Coupled
  std::optional<FluidParticleCoupling> coupling;  // kind Coupled
  GasStepDiagnostics last_gas_step;
  std::int64_t pressure_iterations = 0;  // summed over the run

  bool has_particles() const { return kind != RunKind::Gas; }

 private:
  double gas_kinetic_energy_J();
  CellVectorField gas_velocity_;  // scratch of the time series
};

}  // namespace fluidbed
