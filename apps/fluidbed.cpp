// fluidbed: CFD-DEM of dense gas-fluidized beds of spherocylinders.
#include <omp.h>

#include <CLI/CLI.hpp>
#include <iostream>

#include "fluidbed/config.hpp"
#include "fluidbed/io/progress.hpp"
#include "fluidbed/simulation.hpp"
#include "fluidbed/version.hpp"

namespace {

int run_command(const std::string& config_path, int threads, const std::string& output_dir) {
  using namespace fluidbed;
  const Config config = load_config(config_path);
  if (threads > 0) omp_set_num_threads(threads);
  RunOptions options;
  if (!output_dir.empty()) options.output_dir = output_dir;
  options.log = &std::cout;
  options.terminal = ProgressReporter::stdout_is_terminal();
  std::cout << "fluidbed " << kVersion << " (" << kGitCommit << "), " << omp_get_max_threads()
            << " thread(s), config " << config_path << "\n";
  const RunSummary s = run_simulation(config, options);
  std::cout << "done: " << s.steps << " DEM steps, " << s.simulated_time_s << " s simulated in " << s.wall_time_s
            << " s wall";
  if (s.wall_time_s > 0 && s.steps > 0) std::cout << " (" << static_cast<double>(s.steps) / s.wall_time_s << " steps/s)";
  std::cout << "\nbed height " << s.bed.height_m << " m, deepest overlap " << s.max_overlap_m << " m ("
            << 100.0 * s.max_overlap_m / config.shape.width() << " % of the width)";
  if (s.bed.outside_box > 0) std::cout << ", " << s.bed.outside_box << " particle(s) reaching outside the box";
  std::cout << "\noutput: " << s.output_dir.string() << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"fluidbed: CFD-DEM simulation of dense gas-fluidized beds of spherocylinders"};
  app.set_version_flag("--version", std::string(fluidbed::kVersion) + " (" + fluidbed::kGitCommit + ")");
  app.require_subcommand(1);

  std::string config_path, output_dir;
  int threads = 0;
  CLI::App* run = app.add_subcommand("run", "Run a simulation from a JSON config (keys: docs/config.md)");
  run->add_option("config", config_path, "JSON config file")->required()->check(CLI::ExistingFile);
  run->add_option("--threads", threads, "OpenMP threads (default: OMP_NUM_THREADS or all cores)")
      ->check(CLI::PositiveNumber);
  run->add_option("--output", output_dir, "Output folder (overrides output.dir in the config)");

  CLI11_PARSE(app, argc, argv);
  try {
    if (run->parsed()) return run_command(config_path, threads, output_dir);
  } catch (const fluidbed::ConfigError& e) {
    std::cerr << "fluidbed: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "fluidbed: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
