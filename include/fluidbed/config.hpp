#pragma once
// The typed, validated form of a run's JSON config. Data flows one way: config -> state -> step
// -> output; nothing downstream reads JSON. Every key, unit and default: docs/config.md.
#include <nlohmann/json.hpp>

#include <cstdint>
#include <filesystem>
#include <string>

#include "fluidbed/analysis/analysis_config.hpp"
#include "fluidbed/cfd/gas_config.hpp"
#include "fluidbed/config_reader.hpp"
#include "fluidbed/coupling/coupling_config.hpp"
#include "fluidbed/shape.hpp"
#include "fluidbed/vec.hpp"

namespace fluidbed {

struct ContactConfig {
  double k_n = 5000.0;          // N/m, normal spring
  double k_t = 5000.0 * 2 / 7;  // N/m, tangential spring
  double e_n = 0.9;             // particle-particle normal restitution
  double e_n_wall = 0.9;        // particle-wall normal restitution
  double mu = 0.3;              // particle-particle Coulomb friction
  double mu_wall = 0.3;         // particle-wall Coulomb friction
  double eta_t_over_eta_n = 1.0;
};

struct NeighborConfig {
  double skin_m = 0.0;  // Verlet skin; default set from the particle width
};

struct DemConfig {
  double dt_s = 1e-5;
  ContactConfig contact;
  NeighborConfig neighbor;
};

enum class InitialKind { Generate, Hdf5, Csv };

struct GenerateConfig {
  long long count = 0;
  Vec3 region_min = Vec3::Zero();
  Vec3 region_max = Vec3::Zero();
  std::uint64_t seed = 1;
  long long max_attempts_per_particle = 10000;
};

struct SettleConfig {
  bool enabled = true;
  double kinetic_energy_J = 0.0;  // stop once total kinetic energy is below this
  double min_time_s = 0.0;        // and at least this much time has passed
  double max_time_s = 5.0;        // an error if not settled by then
};

struct InitialConfig {
  InitialKind kind = InitialKind::Generate;
  GenerateConfig generate;
  SettleConfig settle;
  std::filesystem::path file;  // for hdf5 / csv
};

struct OutputConfig {
  std::filesystem::path dir;
  double snapshot_interval_s = 0.0;  // 0: only the final state
  double progress_interval_s = 1.0;  // wall-clock seconds between progress lines
  double timeseries_interval_s = 0.0;  // simulated time between time-series rows (0: 10 outer steps)
  double checkpoint_interval_s = 0.1;  // simulated time between checkpoints (0: only at the end and on a signal)
};

struct Config {
  Vec3 box_m = Vec3::Zero();  // the box spans [0, box_m] in x, y, z
  Vec3 gravity_m_s2 = Vec3(0, 0, -9.81);
  bool has_particles = true;  // false only for gas-only runs (no "particles" object)
  bool frozen_particles = false;  // particles held in place (packed-bed checks): no DEM steps
  Spherocylinder shape;
  DemConfig dem;
  InitialConfig initial;
  GasConfig gas;
  CouplingConfig coupling;  // used when the gas is enabled and there are particles
  AnalysisConfig analysis;  // time-averaged profiles, accumulated when the gas is enabled and there are particles
  double end_time_s = 0.0;
  OutputConfig output;
  nlohmann::json source;  // the config as given, stored in every output file
};

// Parses and validates; throws ConfigError naming the key path on any problem.
Config parse_config(const nlohmann::json& j, const std::string& default_output_dir = "runs/run");
Config load_config(const std::filesystem::path& file);

}  // namespace fluidbed
