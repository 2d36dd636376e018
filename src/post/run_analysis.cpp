#include "fluidbed/post/run_analysis.hpp"

#include <cmath>
#include <fstream>
#include <iomanip>
#include <limits>
#include <ostream>
#include <sstream>
#include <stdexcept>

#include "fluidbed/post/plotting.hpp"
#include "fluidbed/record/run_recorder.hpp"
#include "fluidbed/io/atomic_file.hpp"
#include "fluidbed/io/hdf5_util.hpp"

namespace fluidbed {

namespace fs = std::filesystem;

Config load_run_config(const fs::path& run_dir) {
  const fs::path file = run_dir / "config.json";
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file.string() + ": cannot open (not a fluidbed run folder?)");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in, nullptr, true, true);
  } catch (const nlohmann::json::parse_error& e) {
    throw std::runtime_error(file.string() + ": not valid JSON: " + e.what());
  }
  if (j.contains("particles") && j["particles"].contains("initial")) {
    auto& init = j["particles"]["initial"];
    const std::string type = init.value("type", "generate");
    if ((type == "hdf5" || type == "csv") && fs::exists(run_dir / "initial.h5")) {
      init = {{"type", "hdf5"}, {"file", (run_dir / "initial.h5").string()}};
    }
  }
  try {
    return parse_config(j, run_dir.string());
  } catch (const ConfigError& e) {
    throw std::runtime_error(file.string() + ": " + e.what());
  }
}

namespace {

double snapshot_time(const fs::path& p) {
  h5::Handle f = h5::open_file_read_only(p);
  return h5::read_double_attribute(f.id(), "time", p.string());
}

std::int64_t particle_count(const fs::path& p) {
  h5::Handle f = h5::open_file_read_only(p);
  if (!h5::has_link(f.id(), "particles")) return 0;
  h5::Handle g = h5::open_group(f.id(), "particles", p.string());
  return h5::read_int64_attribute(g.id(), "count", p.string());
}

std::string number(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

}  // namespace

RunAnalysis analyze_run(const fs::path& run_dir, const std::string& label, const AnalyzeOptions& o) {
  RunAnalysis r;
  r.label = label;
  r.run_dir = run_dir;
  const Config config = load_run_config(run_dir);
  if (!(config.gas.enabled && config.has_particles)) {
    throw std::runtime_error(run_dir.string() + ": the profiles need a coupled run (gas and particles)");
  }
  const auto series = run_snapshot_series(run_dir);
  if (series.empty()) throw std::runtime_error(run_dir.string() + ": no snapshots/ and no final.h5: the run has not produced output yet");
  const double end = snapshot_time(series.back());

  r.from_s = o.from_s.value_or(config.analysis.from_s);
  r.to_s = o.to_s ? *o.to_s : config.analysis.to_s.value_or(end);
  if (r.from_s > end + 1e-9) {
    throw std::runtime_error(run_dir.string() + ": the averaging window starts at " + number(r.from_s) +
                             " s, but the run's output ends at " + number(end) + " s (use --from)");
  }
  if (r.to_s < r.from_s) throw std::runtime_error("--to (" + number(r.to_s) + " s) is before --from (" + number(r.from_s) + " s)");

  const auto& c = config.gas.cells;
  const MacGrid grid(c[0], c[1], c[2], config.box_m);
  const std::vector<double> heights = o.heights_m.value_or(config.analysis.heights_m);
  const double y0 = o.row_y_m ? (*o.row_y_m)[0] : config.analysis.row_y_min_m;
  const double y1 = o.row_y_m ? (*o.row_y_m)[1] : config.analysis.row_y_max_m;
  ProfileLayout layout;
  try {
    layout = ProfileLayout::make(grid, heights, y0, y1);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(run_dir.string() + ": " + e.what());
  }

  std::optional<ProfileSums> sums;
  const fs::path online_file = run_dir / kProfilesFileName;
  if (o.source != ProfileSource::snapshots) {
    std::string why_not;
    if (!fs::exists(online_file)) {
      why_not = "no " + online_file.string();
    } else {
      const ProfileAccumulator acc = ProfileAccumulator::read(online_file);
      double last = -std::numeric_limits<double>::infinity();
      for (const auto& b : acc.blocks()) last = std::max(last, b.sums.time_last_s);
      if (!acc.layout().same_cells(layout)) {
        why_not = online_file.string() + " was accumulated for other heights or another row";
      } else if (r.to_s >= end - 1e-9 && last < end - acc.sample_interval_s() - 1e-9) {
        // The run was killed between final.h5 and the last profiles.h5 write.
        why_not = online_file.string() + " ends at " + number(last) + " s, before the run's output (" + number(end) + " s)";
      } else {
        ProfileSums s = acc.window(r.from_s, r.to_s);
        if (s.samples == 0) {
          why_not = online_file.string() + " has no whole block of " + number(acc.block_s()) + " s in [" +
                    number(r.from_s) + ", " + number(r.to_s) + "] s";
        } else {
          sums = std::move(s);
          r.profile_source = "profiles.h5";
          if (sums->time_first_s > r.from_s + acc.block_s()) {
            r.notes.push_back("profiles.h5 averages from " + number(sums->time_first_s) +
                              " s (whole blocks only); --source snapshots uses every snapshot after --from");
          }
        }
      }
    }
    if (!sums && o.source == ProfileSource::online) throw std::runtime_error("--source online: " + why_not);
    if (!sums) r.notes.push_back(why_not + "; averaging the snapshots instead");
  }
  if (!sums) {
    ProfileSums s = profile_sums_from_snapshots(series, layout, r.from_s, r.to_s);
    if (s.samples == 0) {
      throw std::runtime_error(run_dir.string() + ": no snapshot in [" + number(r.from_s) + ", " + number(r.to_s) +
                               "] s (output.snapshot_interval too coarse for the window?)");
    }
    sums = std::move(s);
    r.profile_source = "snapshots";
  }
  r.profiles = average_profiles(layout, *sums);

  const fs::path ts = run_dir / "timeseries.csv";
  if (fs::exists(ts)) {
    r.timeseries = read_csv_table(ts);
    r.has_timeseries = r.timeseries.has("time_s");
    if (r.has_timeseries) {
      const fs::path first = fs::exists(run_dir / "initial.h5") ? run_dir / "initial.h5" : series.front();
      const double weight = buoyant_bed_weight_per_area(config, static_cast<std::size_t>(particle_count(first)));
      r.bed = bed_diagnostics(r.timeseries, r.from_s, r.to_s, weight);
      if (r.bed.has_pressure_drop && r.bed.pressure_drop_pa.samples < 16) {
        r.notes.push_back("only " + std::to_string(r.bed.pressure_drop_pa.samples) +
                          " time-series rows in the window: no dominant frequency");
      }
    }
  } else {
    r.notes.push_back("no timeseries.csv: no bed diagnostics");
  }
  return r;
}

namespace {

void write_wide(const fs::path& file, const std::vector<RunAnalysis>& runs,
                const std::vector<double> ProfileAverages::*field) {
  const ProfileAverages& first = runs.front().profiles;
  std::ostringstream os;
  os << std::setprecision(10) << "height_m,x_index,x_m,x_over_width";
  for (const auto& r : runs) os << "," << r.label;
  os << "\n";
  const MacGrid& g = first.layout.grid;
  for (std::size_t h = 0; h < first.layout.heights_m.size(); ++h) {
    for (int i = 0; i < g.nx; ++i) {
      const double x = (i + 0.5) * g.dx_m;
      os << first.layout.heights_m[h] << "," << i << "," << x << "," << x / g.lx_m;
      const std::size_t s = h * static_cast<std::size_t>(g.nx) + static_cast<std::size_t>(i);
      for (const auto& r : runs) {
        const double v = (r.profiles.*field)[s];
        os << ",";
        if (std::isfinite(v)) os << v;
        else os << "nan";
      }
      os << "\n";
    }
  }
  write_text_file_atomically(file, os.str());
}

}  // namespace

AnalysisOutputs write_analysis(const std::vector<RunAnalysis>& runs, const fs::path& out_dir, bool plots) {
  AnalysisOutputs out;
  if (runs.empty()) return out;
  std::error_code error;
  fs::create_directories(out_dir, error);
  if (error) throw std::runtime_error(out_dir.string() + ": cannot create (" + error.message() + ")");
  for (const auto& r : runs) {
    const auto& a = runs.front().profiles.layout;
    const auto& b = r.profiles.layout;
    if (a.grid.nx != b.grid.nx || a.heights_m != b.heights_m) {
      throw std::runtime_error("runs " + runs.front().label + " and " + r.label +
                               " have different x cells or heights: one figure cannot hold both");
    }
  }
  std::string profiles = profiles_csv_header();
  for (const auto& r : runs) profiles += profiles_csv_rows(r.label, r.profiles);
  const fs::path profiles_csv = out_dir / "profiles.csv";
  write_text_file_atomically(profiles_csv, profiles);
  out.files.push_back(profiles_csv);
  write_wide(out_dir / "v_z.csv", runs, &ProfileAverages::v_z_m_s);
  write_wide(out_dir / "eps_f.csv", runs, &ProfileAverages::eps_f);
  write_wide(out_dir / "orientation.csv", runs, &ProfileAverages::uz2_minus_third);
  for (const char* f : {"v_z.csv", "eps_f.csv", "orientation.csv"}) out.files.push_back(out_dir / f);

  bool any_series = false;
  std::string stats = bed_diagnostics_csv_header();
  std::ostringstream series, spectrum;
  series << std::setprecision(10) << "run,time_s,pressure_drop_pa,bed_height_m\n";
  spectrum << std::setprecision(8) << "run,frequency_hz,power_normalised\n";
  for (const auto& r : runs) {
    if (!r.has_timeseries) continue;
    any_series = true;
    stats += bed_diagnostics_csv_rows(r.label, r.bed);
    const auto& t = r.timeseries.column("time_s");
    const std::vector<double> none(t.size(), std::numeric_limits<double>::quiet_NaN());
    const auto& dp = r.timeseries.has("pressure_drop_pa") ? r.timeseries.column("pressure_drop_pa") : none;
    const auto& h = r.timeseries.has("bed_height_m") ? r.timeseries.column("bed_height_m") : none;
    for (std::size_t i = 0; i < t.size(); ++i) {
      series << r.label << "," << t[i] << ",";
      if (std::isfinite(dp[i])) series << dp[i];
      series << ",";
      if (std::isfinite(h[i])) series << h[i];
      series << "\n";
    }
    const auto& ps = r.bed.pressure_drop_pa.spectrum;
    double peak = 0.0;
    for (double p : ps.power) peak = std::max(peak, p);
    for (std::size_t k = 0; k < ps.power.size(); ++k) {
      spectrum << r.label << "," << ps.frequency_hz[k] << "," << (peak > 0 ? ps.power[k] / peak : 0.0) << "\n";
    }
  }
  if (any_series) {
    write_text_file_atomically(out_dir / "bed_diagnostics.csv", stats);
    write_text_file_atomically(out_dir / "bed_series.csv", series.str());
    write_text_file_atomically(out_dir / "pressure_spectrum.csv", spectrum.str());
    for (const char* f : {"bed_diagnostics.csv", "bed_series.csv", "pressure_spectrum.csv"}) out.files.push_back(out_dir / f);
  }
  if (!plots) return out;
  std::string warning = run_plot_script("plot_profiles.py", {profiles_csv.string(), "--out-dir", out_dir.string()});
  if (warning.empty()) {
    for (const char* f : {"v_z.png", "eps_f.png", "orientation.png"}) out.files.push_back(out_dir / f);
  } else {
    out.warnings.push_back(warning);
    return out;  // the same reason would stop the next figure
  }
  if (any_series) {
    warning = run_plot_script("plot_bed.py", {"--series", (out_dir / "bed_series.csv").string(), "--spectrum",
                                              (out_dir / "pressure_spectrum.csv").string(), "--stats",
                                              (out_dir / "bed_diagnostics.csv").string(), "--out",
                                              (out_dir / "bed.png").string()});
    if (warning.empty()) out.files.push_back(out_dir / "bed.png");
    else out.warnings.push_back(warning);
  }
  return out;
}

void print_analysis_summary(std::ostream& os, const std::vector<RunAnalysis>& runs) {
  for (const auto& r : runs) {
    os << r.label << ": profiles from " << r.profile_source << ", " << r.profiles.samples << " samples in ["
       << r.profiles.time_first_s << ", " << r.profiles.time_last_s << "] s";
    if (r.has_timeseries && r.bed.has_pressure_drop) {
      const auto& d = r.bed.pressure_drop_pa;
      os << std::setprecision(4) << "; pressure drop " << d.mean << " +- " << d.std_dev << " Pa";
      if (std::isfinite(r.bed.bed_weight_per_area_pa)) os << " (bed weight " << r.bed.bed_weight_per_area_pa << " Pa)";
      if (std::isfinite(d.dominant_frequency_hz)) os << ", dominant frequency " << d.dominant_frequency_hz << " Hz";
    }
    if (r.has_timeseries) {
      os << std::setprecision(4) << "; bed height " << r.bed.bed_height_m.mean << " +- " << r.bed.bed_height_m.std_dev << " m";
    }
    os << std::setprecision(6) << "\n";
    for (const auto& n : r.notes) os << "  note: " << n << "\n";
  }
}

}  // namespace fluidbed
