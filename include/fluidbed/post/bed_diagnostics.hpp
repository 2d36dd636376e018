#pragma once
// Whole-bed diagnostics from a run's timeseries.csv: mean, standard deviation, range and dominant
// frequency of the gas pressure drop and of the bed height over a time window.
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "fluidbed/post/spectrum.hpp"
#include "fluidbed/run/config.hpp"

namespace fluidbed {

// A numeric CSV with a header row; empty or non-numeric cells read as NaN.
struct CsvTable {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> values;  // per column
  bool has(const std::string& column) const;
  const std::vector<double>& column(const std::string& name) const;  // throws std::runtime_error if absent
  std::string source;
};
CsvTable read_csv_table(const std::filesystem::path& file);  // throws std::runtime_error naming the file

struct SeriesStats {
  std::size_t samples = 0;
  double time_from_s = 0.0, time_to_s = 0.0;
  double mean = std::numeric_limits<double>::quiet_NaN();
  double std_dev = std::numeric_limits<double>::quiet_NaN();  // population standard deviation
  double min = std::numeric_limits<double>::quiet_NaN();
  double max = std::numeric_limits<double>::quiet_NaN();
  double dominant_frequency_hz = std::numeric_limits<double>::quiet_NaN();  // NaN with fewer than 16 samples
  PowerSpectrum spectrum;
};

// Statistics of value(t) over samples with from_s <= t <= to_s (NaN values skipped). A series
// with uneven sampling is interpolated linearly onto its median interval for the spectrum.
SeriesStats series_stats(const std::vector<double>& time_s, const std::vector<double>& value, double from_s,
                         double to_s);

struct BedDiagnostics {
  bool has_pressure_drop = false;
  SeriesStats pressure_drop_pa;
  SeriesStats bed_height_m;
  double bed_weight_per_area_pa = std::numeric_limits<double>::quiet_NaN();
};

// timeseries: a run's timeseries.csv. weight: buoyant bed weight per area (NaN if unknown).
BedDiagnostics bed_diagnostics(const CsvTable& timeseries, double from_s, double to_s, double bed_weight_per_area_pa);

// N m |g| (1 - rho_f / rho_p) / (Lx Ly): what the pressure drop of a fluidized bed carries.
double buoyant_bed_weight_per_area(const Config& config, std::size_t particle_count);

std::string bed_diagnostics_csv_header();
std::string bed_diagnostics_csv_rows(const std::string& label, const BedDiagnostics& d);

}  // namespace fluidbed
