#include "fluidbed/record/time_series.hpp"

#include <cmath>
#include <sstream>

#include "fluidbed/io/atomic_file.hpp"

namespace fluidbed {

void TimeSeries::add(const TimeSeriesRow& r) {
  std::ostringstream row;
  row.precision(9);
  row << r.time_s;
  if (r.particles) {
    row << "," << r.particles->bed_height_m << "," << r.particles->kinetic_energy_J << "," << r.particles->max_overlap_m;
  } else {
    row << ",,,";
  }
  if (with_gas_ && r.gas) {
    const GasStepDiagnostics& d = r.gas->step;
    row << "," << r.gas->inlet_velocity_m_s << "," << d.pressure_drop_pa << "," << d.mass_imbalance_max << ","
        << d.mass_imbalance_global << "," << d.clamped_cells << "," << d.pressure_iterations << "," << d.cfl << ","
        << r.gas->kinetic_energy_J;
  }
  // Appended last, so the columns before them keep their places in every kind of run.
  if (r.particles) {
    row << "," << r.particles->wall_force_z_N << "," << r.particles->side_wall_force_z_N << ","
        << r.particles->momentum_z_kg_m_s;
  } else {
    row << ",,,";
  }
  if (with_gas_) {
    row << ",";
    if (r.largest_layer_void_fraction_under_a_plug && std::isfinite(*r.largest_layer_void_fraction_under_a_plug)) {
      row << *r.largest_layer_void_fraction_under_a_plug;
    }
  }
  rows_ += row.str() + "\n";
}

void TimeSeries::write(const std::filesystem::path& file) const {
  std::string header = "time_s,bed_height_m,particle_kinetic_energy_J,max_overlap_m";
  if (with_gas_) {
    header += ",inlet_velocity_m_s,pressure_drop_pa,mass_imbalance_max,mass_imbalance_global,clamped_cells,pressure_iterations,cfl,"
              "gas_kinetic_energy_J";
  }
  header += ",wall_force_z_N,side_wall_force_z_N,particle_momentum_z_kg_m_s";
  if (with_gas_) header += "," + std::string(kSlugIndicatorColumn);
  write_text_file_atomically(file, header + "\n" + rows_);
}

}  // namespace fluidbed
