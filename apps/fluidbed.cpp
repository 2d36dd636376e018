// fluidbed: CFD-DEM of dense gas-fluidized beds of spherocylinders.
#include <omp.h>

#include <CLI/CLI.hpp>
#include <iostream>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <iomanip>
#include <array>
#include <filesystem>
#include <optional>

#include "fluidbed/tools/bench.hpp"
#include "fluidbed/post/ovito_dump.hpp"
#include "fluidbed/post/quicklook.hpp"
#include "fluidbed/post/run_analysis.hpp"
#include "fluidbed/tools/sweep.hpp"
#include "fluidbed/record/xdmf.hpp"
#include "fluidbed/closures/particle_fluid_force.hpp"
#include "fluidbed/run/config.hpp"
#include "fluidbed/core/interrupt.hpp"
#include "fluidbed/io/checkpoint.hpp"
#include "fluidbed/io/progress.hpp"
#include "fluidbed/run/simulation.hpp"
#include "fluidbed/version.hpp"

namespace {

struct RunArguments {
  std::string config_path, output_dir, resume_dir, restart_file;
  int threads = 0;
  double end_time = -1.0;
};

int run_command(const RunArguments& args) {
  using namespace fluidbed;
  const std::string& config_path = args.config_path;
  const double end_time = args.end_time;
  const int threads = args.threads;
  Config config = load_config(config_path);
  if (end_time >= 0.0) {
    config.end_time_s = end_time;
    config.source["time"]["end"] = end_time;  // the config stored with the output says what ran
  }
  if (threads > 0) omp_set_num_threads(threads);
  RunOptions options;
  if (!args.output_dir.empty()) options.output_dir = args.output_dir;
  if (!args.resume_dir.empty()) {
    options.output_dir = args.resume_dir;
    options.resume_from = std::filesystem::path(args.resume_dir) / kCheckpointFileName;
  }
  if (!args.restart_file.empty()) options.resume_from = args.restart_file;
  options.catch_signals = true;
  options.log = &std::cout;
  options.terminal = ProgressReporter::stdout_is_terminal();
  std::cout << "fluidbed " << kVersion << " (" << kGitCommit << "), " << omp_get_max_threads()
            << " thread(s), config " << config_path << "\n";
  const RunSummary s = run_simulation(config, options);
  if (s.interrupted_by != 0) {
    std::cout << std::flush;
    std::cerr << "fluidbed: interrupted by " << signal_name(s.interrupted_by) << " at t = " << s.simulated_time_s
              << " s; checkpoint written to " << s.checkpoint.string() << "; continue with: fluidbed run "
              << config_path << " --resume " << s.output_dir.string();
    if (end_time >= 0.0) std::cerr << " --end " << end_time;
    std::cerr << "\n";
    return 128 + s.interrupted_by;
  }
  std::cout << "done: " << s.steps << (config.gas.enabled ? " CFD steps, " : " DEM steps, ") << s.simulated_time_s << " s simulated in " << s.wall_time_s
            << " s wall";
  const std::int64_t steps_run = s.steps - std::max<std::int64_t>(0, s.resumed_from_step);
  if (s.wall_time_s > 0 && steps_run > 0) std::cout << " (" << static_cast<double>(steps_run) / s.wall_time_s << " steps/s)";
  if (config.has_particles) {
    std::cout << "\nbed height " << s.bed.height_m << " m, deepest overlap " << s.max_overlap_m << " m ("
              << 100.0 * s.max_overlap_m / config.shape.width() << " % of the width)";
    if (s.bed.outside_box > 0) std::cout << ", " << s.bed.outside_box << " particle(s) reaching outside the box";
  }
  if (config.gas.enabled && s.steps > 0) {
    std::cout << "\ngas: pressure drop " << s.last_gas_step.pressure_drop_pa << " Pa, "
              << static_cast<double>(s.pressure_iterations) / static_cast<double>(s.steps)
              << " pressure iterations per step, CFL " << s.last_gas_step.cfl << ", clamped cells "
              << s.last_gas_step.clamped_cells;
  }
  std::cout << "\noutput: " << s.output_dir.string() << "\n";
  return 0;
}

// What each lift model does for the configured particle, before a day is spent on a run.
int closures_command(double reynolds, double void_fraction, std::vector<double> alphas_deg, bool csv,
                     const std::string& config_path) {
  using namespace fluidbed;
  Spherocylinder shape = Spherocylinder::from_length_width(0.012, 0.003, 1297.0);
  closures::FluidProperties fluid;
  closures::ForceModel model;
  if (!config_path.empty()) {
    const Config config = load_config(config_path);
    if (!config.has_particles) throw ConfigError("config: " + config_path + " has no particles");
    shape = config.shape;
    fluid = {config.gas.density_kg_m3, config.gas.viscosity_pa_s};
    model = config.coupling.force_model;
  }
  if (alphas_deg.empty()) {
    for (int a = 0; a <= 90; a += 5) alphas_deg.push_back(a);
  }
  const double d = shape.volume_equivalent_diameter();
  const double speed = reynolds * fluid.viscosity_pa_s / (void_fraction * fluid.density_kg_m3 * d);
  const char* columns[] = {"alpha_deg", "C_D", "chi", "C_L_hoerner", "C_L_zastawny", "F_drag_N", "F_lift_hoerner_N",
                           "F_lift_zastawny_N", "F_lift_zastawny_difelice_N"};
  if (!csv) {
    std::cout << "particle: length " << shape.total_length() << " m, width " << shape.width() << " m, d_p " << d
              << " m, Phi " << shape.sphericity() << "; gas rho " << fluid.density_kg_m3 << " kg/m3, mu "
              << fluid.viscosity_pa_s << " Pa s\nRe_p " << reynolds << ", eps_f " << void_fraction << " -> slip "
              << speed << " m/s; drag voidage factor eps^(" << model.voidage_exponent_offset << " - chi)\n";
  }
  auto column_width = [&](std::size_t c) { return static_cast<int>(std::max<std::size_t>(12, std::strlen(columns[c]) + 2)); };
  for (std::size_t c = 0; c < std::size(columns); ++c) {
    if (csv) std::cout << (c ? "," : "") << columns[c];
    else std::cout << std::setw(column_width(c)) << columns[c];
  }
  std::cout << "\n";
  constexpr double kDeg = 3.14159265358979323846 / 180.0;
  for (double alpha : alphas_deg) {
    // Slip along z, axis tilted by alpha from it.
    const Vec3 slip(0, 0, speed);
    // Exactly along / across at 0 and 90 deg (cos(90 deg) is 6e-17 in floating point).
    const Vec3 axis(alpha == 0.0 ? 0.0 : std::sin(alpha * kDeg), 0.0, alpha == 90.0 ? 0.0 : std::cos(alpha * kDeg));
    auto with_lift = [&](closures::LiftModel lift) {
      closures::ForceModel m = model;
      m.lift = lift;
      return closures::particle_fluid_force(slip, axis, void_fraction, shape, fluid, m);
    };
    const auto hoerner = with_lift(closures::LiftModel::Hoerner);
    const auto zastawny = with_lift(closures::LiftModel::Zastawny);
    const auto zastawny_df = with_lift(closures::LiftModel::ZastawnyDiFelice);
    const double values[] = {alpha, hoerner.drag_coefficient, hoerner.chi, hoerner.lift_coefficient,
                             zastawny.lift_coefficient, hoerner.drag(slip).norm(), hoerner.lift.norm(),
                             zastawny.lift.norm(), zastawny_df.lift.norm()};
    for (std::size_t c = 0; c < std::size(values); ++c) {
      if (csv) std::cout << (c ? "," : "") << std::setprecision(8) << values[c];
      else std::cout << std::setw(column_width(c)) << std::setprecision(6) << values[c];
    }
    std::cout << "\n";
  }
  return 0;
}

struct AnalyzeArgs {
  std::vector<std::string> run_dirs;
  double from = -1.0, to = -1.0;
  std::vector<double> heights, row_y;
  std::string source = "auto", out;
  bool no_plots = false;
};

int analyze_command(const AnalyzeArgs& a) {
  using namespace fluidbed;
  namespace fs = std::filesystem;
  AnalyzeOptions o;
  if (a.from >= 0.0) o.from_s = a.from;
  if (a.to >= 0.0) o.to_s = a.to;
  if (!a.heights.empty()) o.heights_m = a.heights;
  if (!a.row_y.empty()) o.row_y_m = std::array<double, 2>{a.row_y[0], a.row_y[1]};
  o.source = a.source == "online" ? ProfileSource::online
                                  : (a.source == "snapshots" ? ProfileSource::snapshots : ProfileSource::automatic);
  if (a.run_dirs.size() > 1 && a.out.empty()) {
    throw std::runtime_error("analyze: several run folders need --out DIR for the combined figures");
  }
  std::vector<RunAnalysis> runs;
  for (const auto& d : a.run_dirs) {
    const fs::path dir = fs::path(d).lexically_normal();
    const std::string label = (dir.filename().empty() ? dir.parent_path() : dir).filename().string();
    runs.push_back(analyze_run(dir, label, o));
  }
  const fs::path out = a.out.empty() ? fs::path(a.run_dirs.front()) / "analysis" : fs::path(a.out);
  const AnalysisOutputs written = write_analysis(runs, out, !a.no_plots);
  print_analysis_summary(std::cout, runs);
  for (const auto& w : written.warnings) std::cerr << "fluidbed: warning: " << w << "\n";
  std::cout << "written to " << out.string() << ":";
  for (const auto& f : written.files) std::cout << " " << f.filename().string();
  std::cout << "\n";
  return 0;
}

int export_command(const std::string& run_dir, const std::string& format, const std::string& ovito_out) {
  using namespace fluidbed;
  namespace fs = std::filesystem;
  const fs::path dir(run_dir);
  if (format == "all" || format == "xdmf") {
    write_xdmf(dir / kRunXdmfName, run_xdmf_frames(dir));
    std::cout << "ParaView: " << (dir / kRunXdmfName).string() << "\n";
  }
  if (format == "all" || format == "ovito") {
    const Config config = load_run_config(dir);
    if (!config.has_particles) throw std::runtime_error(run_dir + ": no particles to export for OVITO");
    std::vector<fs::path> frames;
    if (fs::exists(dir / "initial.h5")) frames.push_back(dir / "initial.h5");
    for (const auto& p : run_snapshot_series(dir)) frames.push_back(p);
    const fs::path out = ovito_out.empty() ? dir / "particles.dump" : fs::path(ovito_out);
    write_ovito_dump(out, frames, config.box_m);
    std::cout << "OVITO: " << out.string() << " (" << frames.size() << " frames)\n";
  }
  return 0;
}

int plot_command(const std::string& snapshot, const std::string& color, const std::string& out,
                 const std::vector<double>& slab) {
  using namespace fluidbed;
  QuicklookOptions o;
  o.color = color == "orientation" ? QuicklookColor::orientation : QuicklookColor::velocity_z;
  if (!slab.empty()) {
    o.slab_y_min_m = slab[0];
    o.slab_y_max_m = slab[1];
  }
  o.out = out.empty() ? std::filesystem::path(snapshot).replace_extension(".png") : std::filesystem::path(out);
  const std::string warning = plot_snapshot(snapshot, o);
  if (!warning.empty()) {
    std::cerr << "fluidbed: error: " << warning << "\n";
    return 1;
  }
  return 0;  // the script names the figure
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"fluidbed: CFD-DEM simulation of dense gas-fluidized beds of spherocylinders"};
  app.set_version_flag("--version", std::string(fluidbed::kVersion) + " (" + fluidbed::kGitCommit + ")");
  app.require_subcommand(1);

  RunArguments run_args;
  CLI::App* run = app.add_subcommand("run", "Run a simulation from a JSON config (keys: docs/config.md)");
  run->add_option("config", run_args.config_path, "JSON config file")->required()->check(CLI::ExistingFile);
  run->add_option("--threads", run_args.threads, "OpenMP threads (default: OMP_NUM_THREADS or all cores)")
      ->check(CLI::PositiveNumber);
  CLI::Option* output = run->add_option("--output", run_args.output_dir, "Output folder (overrides output.dir in the config)");
  run->add_option("--end", run_args.end_time, "Simulated end time, s (overrides time.end in the config)")
      ->check(CLI::NonNegativeNumber);
  CLI::Option* resume = run->add_option("--resume", run_args.resume_dir,
                                        "Continue the run in this folder from its checkpoint.h5 (same config; "
                                        "time.end and output may differ)")
                            ->check(CLI::ExistingDirectory);
  CLI::Option* restart = run->add_option("--restart", run_args.restart_file,
                                         "Continue from this checkpoint file, writing to --output or output.dir")
                             ->check(CLI::ExistingFile);
  resume->excludes(output);
  resume->excludes(restart);

  double reynolds = 0.0, void_fraction = 1.0;
  std::vector<double> alphas;
  bool csv = false;
  std::string closures_config;
  CLI::App* closures_cmd = app.add_subcommand(
      "closures", "Print drag and lift coefficients and forces per angle of attack for the configured particle");
  closures_cmd->add_option("--re", reynolds, "Particle Reynolds number eps rho d_p |v_rel| / mu")
      ->required()->check(CLI::PositiveNumber);
  closures_cmd->add_option("--eps", void_fraction, "Void fraction eps_f (default 1)")->check(CLI::Range(1e-6, 1.0));
  closures_cmd->add_option("--alpha", alphas, "Angles between axis and slip, degrees (default 0, 5, ..., 90)")
      ->check(CLI::Range(0.0, 90.0));
  closures_cmd->add_flag("--csv", csv, "Comma-separated output");
  closures_cmd->add_option("--config", closures_config, "Take particle, gas and closure settings from this config")
      ->check(CLI::ExistingFile);

  fluidbed::BenchOptions bench_options;
  std::string peers_script;
  bool quick = false;
  CLI::App* bench = app.add_subcommand(
      "bench", "Time the DEM, the gas, the paper case and 8k/64k/512k-particle beds; print the table of docs/performance.md");
  bench->add_option("--config", bench_options.base_config, "Base config (default: the paper case)")
      ->check(CLI::ExistingFile)->capture_default_str();
  bench->add_option("--bed", bench_options.bed_file, "Settled bed it starts from (HDF5)")->capture_default_str();
  bench->add_option("--output", bench_options.output_dir, "Folder for the runs and bench.json / bench.md")->capture_default_str();
  bench->add_option("--threads", bench_options.threads, "Thread counts to compare")
      ->check(CLI::PositiveNumber)->capture_default_str();
  bench->add_option("--tiles", bench_options.tiles, "Copies of the bed per axis for the scaling rows (1: 8k, 2: 64k, 4: 512k)")
      ->check(CLI::Range(1, 8))->capture_default_str();
  bench->add_option("--paper-time", bench_options.paper_time_s, "Simulated seconds of the paper-case timing")
      ->check(CLI::PositiveNumber)->capture_default_str();
  bench->add_option("--peers", peers_script, "Also run the LIGGGHTS and pisoFoam peers (benchmarks/peers/run_peers.sh)")
      ->check(CLI::ExistingFile);
  bench->add_flag("--quick", quick, "A two-minute look: 0.02 s of the paper case, 8k and 64k only");
  AnalyzeArgs analyze_args;
  CLI::App* analyze = app.add_subcommand(
      "analyze", "Time-averaged profiles (MODEL.md Eq. 15) and bed diagnostics of run folders, as CSV and PNG");
  analyze->add_option("run_dir", analyze_args.run_dirs, "Run folder(s); several give one line each per figure")
      ->required()->check(CLI::ExistingDirectory);
  analyze->add_option("--from", analyze_args.from, "Start of the averaging window, s (default: the run's analysis.from)")
      ->check(CLI::NonNegativeNumber);
  analyze->add_option("--to", analyze_args.to, "End of the averaging window, s (default: the end of the run)")
      ->check(CLI::NonNegativeNumber);
  analyze->add_option("--heights", analyze_args.heights, "Heights of the profiles, m (default: the run's analysis.heights)");
  analyze->add_option("--row-y", analyze_args.row_y, "y band of the cell row, m: Y_MIN Y_MAX (default: the run's analysis.row_y)")
      ->expected(2);
  analyze->add_option("--source", analyze_args.source,
                      "auto (profiles.h5 when it covers the request, else the snapshots), online or snapshots")
      ->check(CLI::IsMember({"auto", "online", "snapshots"}));
  analyze->add_option("--out", analyze_args.out, "Output folder (default: RUN_DIR/analysis)");
  analyze->add_flag("--no-plots", analyze_args.no_plots, "Write the CSVs only");

  std::string sweep_file;
  fluidbed::SweepOptions sweep_options;
  double sweep_end = -1.0, sweep_from = -1.0, sweep_to = -1.0;
  bool sweep_no_plots = false, sweep_no_analysis = false;
  CLI::App* sweep = app.add_subcommand("sweep", "Run a base config under a list of overrides, then analyse them together");
  sweep->add_option("sweep_file", sweep_file, "Sweep JSON (format: docs/analysis.md)")->required()->check(CLI::ExistingFile);
  sweep->add_option("--jobs", sweep_options.jobs, "Runs at the same time (default 1)")->check(CLI::PositiveNumber);
  sweep->add_option("--threads", sweep_options.threads, "Threads for all runs together, split between the jobs (default: all cores)")
      ->check(CLI::PositiveNumber);
  sweep->add_option("--end", sweep_end, "Simulated end time of every run, s (overrides the sweep's end_time)")
      ->check(CLI::PositiveNumber);
  sweep->add_option("--from", sweep_from, "Start of the averaging window, s")->check(CLI::NonNegativeNumber);
  sweep->add_option("--to", sweep_to, "End of the averaging window, s")->check(CLI::NonNegativeNumber);
  sweep->add_flag("--no-plots", sweep_no_plots, "Write the CSVs only");
  sweep->add_flag("--no-analysis", sweep_no_analysis, "Only run");

  std::string export_dir, export_format = "all", export_ovito;
  CLI::App* export_cmd = app.add_subcommand("export", "Viewer files of a run: run.xdmf (ParaView) and particles.dump (OVITO)");
  export_cmd->add_option("run_dir", export_dir, "Run folder")->required()->check(CLI::ExistingDirectory);
  export_cmd->add_option("--format", export_format, "all, xdmf or ovito")->check(CLI::IsMember({"all", "xdmf", "ovito"}));
  export_cmd->add_option("--ovito-out", export_ovito, "OVITO dump file (default: RUN_DIR/particles.dump)");

  std::string plot_file, plot_color = "vz", plot_out;
  std::vector<double> plot_slab;
  CLI::App* plot = app.add_subcommand("plot", "Quick-look PNG of a snapshot: side view of the bed and the gas void fraction");
  plot->add_option("snapshot", plot_file, "Snapshot (.h5)")->required()->check(CLI::ExistingFile);
  plot->add_option("--color", plot_color, "Colour the particles by vz or orientation")
      ->check(CLI::IsMember({"vz", "orientation"}));
  plot->add_option("--out", plot_out, "PNG file (default: the snapshot's name with .png)");
  plot->add_option("--slab-y", plot_slab, "Only particles with centre y in [Y_MIN, Y_MAX], m")->expected(2);

  CLI11_PARSE(app, argc, argv);
  try {
    if (run->parsed()) return run_command(run_args);
    if (bench->parsed()) {
      bench_options.peers_script = peers_script;
      if (quick) {  // explicit options still win
        if (bench->count("--paper-time") == 0) bench_options.paper_time_s = 0.02;
        if (bench->count("--tiles") == 0) bench_options.tiles = {1, 2};
      }
      fluidbed::run_benchmarks(bench_options, std::cout);
      return 0;
    }
    if (closures_cmd->parsed()) return closures_command(reynolds, void_fraction, alphas, csv, closures_config);
    if (analyze->parsed()) return analyze_command(analyze_args);
    if (sweep->parsed()) {
      if (sweep_end > 0) sweep_options.end_time_s = sweep_end;
      if (sweep_from >= 0) sweep_options.from_s = sweep_from;
      if (sweep_to >= 0) sweep_options.to_s = sweep_to;
      sweep_options.plots = !sweep_no_plots;
      sweep_options.analyze = !sweep_no_analysis;
      sweep_options.log = &std::cout;
      return fluidbed::run_sweep(fluidbed::load_sweep(sweep_file), sweep_options);
    }
    if (export_cmd->parsed()) return export_command(export_dir, export_format, export_ovito);
    if (plot->parsed()) return plot_command(plot_file, plot_color, plot_out, plot_slab);
  } catch (const fluidbed::ConfigError& e) {
    std::cerr << "fluidbed: error: " << e.what() << "\n";
    return 2;
  } catch (const fluidbed::BlowUpError& e) {
    std::cout << std::flush;
    std::cerr << "fluidbed: error: " << e.what() << "\n";
    return 3;
  } catch (const fluidbed::InterruptedError& e) {
    std::cout << std::flush;
    std::cerr << "fluidbed: " << e.what() << "\n";
    return 128 + e.signal();
  } catch (const std::exception& e) {
    std::cerr << "fluidbed: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
