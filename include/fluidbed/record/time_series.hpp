#pragma once
// timeseries.csv: one row per output.timeseries_interval. The whole table is kept in memory and
// rewritten atomically with each snapshot, so the file on disk is always complete; checkpoints
// carry the rows so far (a resumed run rewrites the file from them). Columns: docs/output.md.
#include <filesystem>
#include <optional>
#include <string>

#include "fluidbed/cfd/gas_solver.hpp"

namespace fluidbed {

struct ParticleSeriesValues {
  double bed_height_m = 0.0;
  double kinetic_energy_J = 0.0;  // translational + rotational
  double max_overlap_m = 0.0;     // deepest contact
  double wall_force_z_N = 0.0;       // vertical force of all walls on the particles
  double side_wall_force_z_N = 0.0;  // of the four side walls alone
  double momentum_z_kg_m_s = 0.0;    // total vertical momentum of the particles
};

struct GasSeriesValues {
  double inlet_velocity_m_s = 0.0;  // superficial, after the ramp
  GasStepDiagnostics step;          // of the last CFD step
  double kinetic_energy_J = 0.0;
};

struct TimeSeriesRow {
  double time_s = 0.0;
  std::optional<ParticleSeriesValues> particles;  // empty columns in gas-only runs
  std::optional<GasSeriesValues> gas;             // no gas columns in DEM-only runs
  // Coupled runs: largest_layer_void_fraction_under_a_plug, bed_metrics.hpp.
  std::optional<double> largest_layer_void_fraction_under_a_plug;
};

// The slug indicator's column (coupled runs).
inline constexpr const char* kSlugIndicatorColumn = "max_layer_void_fraction_under_plug";

class TimeSeries {
 public:
  explicit TimeSeries(bool with_gas) : with_gas_(with_gas) {}
  void add(const TimeSeriesRow& row);
  void write(const std::filesystem::path& file) const;
  const std::string& rows() const { return rows_; }
  void restore(std::string rows) { rows_ = std::move(rows); }

 private:
  bool with_gas_;
  std::string rows_;
};

}  // namespace fluidbed
