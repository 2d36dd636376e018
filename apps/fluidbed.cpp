// fluidbed: CFD-DEM of dense gas-fluidized beds of spherocylinders.
#include <omp.h>

#include <CLI/CLI.hpp>
#include <iostream>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <iomanip>
#include <optional>

#include "fluidbed/closures/particle_fluid_force.hpp"
#include "fluidbed/config.hpp"
#include "fluidbed/interrupt.hpp"
#include "fluidbed/io/checkpoint.hpp"
#include "fluidbed/io/progress.hpp"
#include "fluidbed/simulation.hpp"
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

  CLI11_PARSE(app, argc, argv);
  try {
    if (run->parsed()) return run_command(run_args);
    if (closures_cmd->parsed()) return closures_command(reynolds, void_fraction, alphas, csv, closures_config);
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
