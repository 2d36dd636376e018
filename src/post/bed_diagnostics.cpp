#include "fluidbed/post/bed_diagnostics.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace fluidbed {

bool CsvTable::has(const std::string& name) const {
  return std::find(columns.begin(), columns.end(), name) != columns.end();
}

const std::vector<double>& CsvTable::column(const std::string& name) const {
  const auto it = std::find(columns.begin(), columns.end(), name);
  if (it == columns.end()) throw std::runtime_error(source + ": no column " + name);
  return values[static_cast<std::size_t>(it - columns.begin())];
}

CsvTable read_csv_table(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file.string() + ": cannot open");
  CsvTable t;
  t.source = file.string();
  std::string line;
  auto split = [](const std::string& s) {
    std::vector<std::string> cells;
    std::string cell;
    std::istringstream is(s);
    while (std::getline(is, cell, ',')) cells.push_back(cell);
    if (!s.empty() && s.back() == ',') cells.emplace_back();
    return cells;
  };
  if (!std::getline(in, line)) throw std::runtime_error(t.source + ": empty file (no header)");
  t.columns = split(line);
  t.values.resize(t.columns.size());
  std::size_t row = 1;
  while (std::getline(in, line)) {
    ++row;
    if (line.empty()) continue;
    const auto cells = split(line);
    if (cells.size() != t.columns.size()) {
      throw std::runtime_error(t.source + ": line " + std::to_string(row) + " has " + std::to_string(cells.size()) +
                               " cells, the header " + std::to_string(t.columns.size()));
    }
    for (std::size_t c = 0; c < cells.size(); ++c) {
      char* end = nullptr;
      const double v = std::strtod(cells[c].c_str(), &end);
      t.values[c].push_back(end != cells[c].c_str() ? v : std::numeric_limits<double>::quiet_NaN());
    }
  }
  return t;
}

SeriesStats series_stats(const std::vector<double>& time_s, const std::vector<double>& value, double from_s,
                         double to_s) {
  SeriesStats s;
  std::vector<double> t, v;
  for (std::size_t i = 0; i < time_s.size() && i < value.size(); ++i) {
    if (time_s[i] < from_s - 1e-12 || time_s[i] > to_s + 1e-12 || !std::isfinite(value[i])) continue;
    t.push_back(time_s[i]);
    v.push_back(value[i]);
  }
  s.samples = v.size();
  if (v.empty()) return s;
  s.time_from_s = t.front();
  s.time_to_s = t.back();
  double sum = 0.0;
  for (double x : v) sum += x;
  s.mean = sum / static_cast<double>(v.size());
  double sq = 0.0;
  for (double x : v) sq += (x - s.mean) * (x - s.mean);
  s.std_dev = std::sqrt(sq / static_cast<double>(v.size()));
  s.min = *std::min_element(v.begin(), v.end());
  s.max = *std::max_element(v.begin(), v.end());
  if (v.size() < 16) return s;
  std::vector<double> steps;
  for (std::size_t i = 1; i < t.size(); ++i) steps.push_back(t[i] - t[i - 1]);
  std::nth_element(steps.begin(), steps.begin() + static_cast<std::ptrdiff_t>(steps.size() / 2), steps.end());
  const double dt = steps[steps.size() / 2];
  if (!(dt > 0.0)) return s;
  bool uniform = true;
  for (std::size_t i = 1; i < t.size(); ++i) uniform &= std::abs(t[i] - t[i - 1] - dt) <= 1e-6 * dt;
  std::vector<double> even = v;
  if (!uniform) {
    even.clear();
    std::size_t j = 0;
    for (double tk = t.front(); tk <= t.back() + 1e-12 * dt; tk += dt) {
      while (j + 2 < t.size() && t[j + 1] < tk) ++j;
      const double w = t[j + 1] > t[j] ? std::clamp((tk - t[j]) / (t[j + 1] - t[j]), 0.0, 1.0) : 0.0;
      even.push_back((1.0 - w) * v[j] + w * v[j + 1]);
    }
  }
  if (even.size() >= 4) {
    s.spectrum = power_spectrum(even, dt);
    s.dominant_frequency_hz = s.spectrum.dominant_frequency_hz;
  }
  return s;
}

BedDiagnostics bed_diagnostics(const CsvTable& ts, double from_s, double to_s, double weight) {
  BedDiagnostics d;
  d.bed_weight_per_area_pa = weight;
  const auto& t = ts.column("time_s");
  if (ts.has("bed_height_m")) d.bed_height_m = series_stats(t, ts.column("bed_height_m"), from_s, to_s);
  if (ts.has("pressure_drop_pa")) {
    d.has_pressure_drop = true;
    d.pressure_drop_pa = series_stats(t, ts.column("pressure_drop_pa"), from_s, to_s);
  }
  return d;
}

double buoyant_bed_weight_per_area(const Config& c, std::size_t particle_count) {
  if (!c.has_particles) return 0.0;
  const double rho_f = c.gas.enabled ? c.gas.density_kg_m3 : 0.0;
  const double buoyant = c.shape.mass() * (1.0 - rho_f / c.shape.density_kg_m3);
  return static_cast<double>(particle_count) * buoyant * c.gravity_m_s2.norm() / (c.box_m.x() * c.box_m.y());
}

std::string bed_diagnostics_csv_header() {
  return "run,quantity,unit,samples,time_from_s,time_to_s,mean,std,min,max,dominant_frequency_hz,"
         "bed_weight_per_area_pa\n";
}

std::string bed_diagnostics_csv_rows(const std::string& label, const BedDiagnostics& d) {
  std::ostringstream os;
  os << std::setprecision(10);
  auto value = [&](double v) -> std::ostream& {
    if (std::isfinite(v)) os << v;
    else os << "nan";
    return os;
  };
  auto row = [&](const char* quantity, const char* unit, const SeriesStats& s) {
    os << label << "," << quantity << "," << unit << "," << s.samples << ",";
    value(s.time_from_s) << ",";
    value(s.time_to_s) << ",";
    value(s.mean) << ",";
    value(s.std_dev) << ",";
    value(s.min) << ",";
    value(s.max) << ",";
    value(s.dominant_frequency_hz) << ",";
    value(d.bed_weight_per_area_pa) << "\n";
  };
  if (d.has_pressure_drop) row("pressure_drop", "Pa", d.pressure_drop_pa);
  row("bed_height", "m", d.bed_height_m);
  return os.str();
}

}  // namespace fluidbed
