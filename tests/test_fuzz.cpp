// Fuzz tests of the two readers of user text: the config parser and the particle CSV reader.
// Mutated inputs (fixed seeds, so a failure reproduces) must either parse or throw the reader's
// error type (ConfigError; std::runtime_error naming the file): never crash, hang or throw
// anything else. Run under -fsanitize=address,undefined to catch undefined behaviour as well.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "fluidbed/run/config.hpp"
#include "fluidbed/io/particle_csv.hpp"
#include "scratch_dir.hpp"

namespace fluidbed {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) { return testing::fresh_scratch_dir("fuzz", name); }

const char* kConfigs[] = {
    R"({"domain": {"size": [0.1, 0.1, 0.5]}, "gravity": [0, 0, -9.81],
        "particles": {"shape": {"length": 0.012, "width": 0.003}, "density": 1297, "frozen": false,
                      "initial": {"type": "generate", "count": 100, "seed": 4,
                                  "region": {"min": [0, 0, 0.1], "max": [0.1, 0.1, 0.4]},
                                  "settle": {"enabled": true, "kinetic_energy": 1e-6, "min_time": 0.1, "max_time": 2}}},
        "dem": {"dt": 1e-5, "contact": {"k_n": 5000, "k_t": 1400, "e_n": 0.9, "e_n_wall": 0.8, "mu": 0.3,
                                        "mu_wall": 0.2, "eta_t_over_eta_n": 1},
                "neighbor": {"skin": 0.0015}},
        "gas": {"enabled": true, "cells": [4, 4, 20], "dt": 1e-4, "inlet_velocity": 1.95, "inlet_ramp_time": 0.2,
                "side_walls": "no_slip", "algorithm": "piso", "piso_correctors": 2,
                "pressure_solver": {"tolerance": 1e-8, "max_iterations": 200, "preconditioner": "multigrid"},
                "momentum_solver": {"tolerance": 1e-8, "max_iterations": 100}, "eps_min": 0.3,
                "simple": {"max_iterations": 100, "tolerance": 1e-6, "velocity_relaxation": 0.7, "pressure_relaxation": 0.3},
                "diagnostics": {"pressure_drop_low": 0.01, "pressure_drop_high": 0.4}},
        "coupling": {"lift": "zastawny", "satellite_points": 16, "drag_voidage_exponent": "2-chi",
                     "pressure_gradient_force": true},
        "time": {"end": 1.0},
        "output": {"dir": "runs/x", "snapshot_interval": 0.1, "progress_interval": 1, "timeseries_interval": 0.01,
                   "checkpoint_interval": 0.5}})",
    R"({"domain": {"size": [0.1, 0.1, 0.5]},
        "gas": {"enabled": true, "cells": [2, 2, 10], "inlet_velocity": 0.5,
                "porous_zone": {"min": [0, 0, 0.1], "max": [0.1, 0.1, 0.2], "void_fraction": 0.5,
                                "linear_coefficient": 100, "quadratic_coefficient": 10}},
        "time": {"end": 0.01}})",
    R"({"domain": {"size": [0.1, 0.1, 0.1]},
        "particles": {"shape": {"radius": 0.0015, "shaft_length": 0.009}, "density": 1297,
                      "initial": {"type": "csv", "file": "CSV_FILE"}},
        "time": {"end": 0.01}})",
};

// A value of any JSON type, biased towards the edges that validation must catch.
nlohmann::json random_value(std::mt19937_64& rng) {
  static const double numbers[] = {0.0, -0.0, 1.0, -1.0, 1e-300, 1e300, -1e300, 0.5, 1e-5, 3.0, 1e5, 1e18, 2.5e9};
  switch (rng() % 11) {
    case 0: return numbers[rng() % std::size(numbers)];
    case 1: return static_cast<std::int64_t>(rng());  // any integer, negative too
    case 2: return static_cast<std::uint64_t>(rng());  // beyond int64
    case 3: return std::uniform_real_distribution<double>(-10, 10)(rng);
    case 4: return rng() % 2 == 0;
    case 5: return nullptr;
    case 6: return std::string(rng() % 2 ? "generate" : "csv");
    case 7: return std::string(rng() % 20, static_cast<char>('a' + rng() % 26));
    case 8: return nlohmann::json::array({random_value(rng), 0.1, 0.1});
    case 9: return nlohmann::json::object();
    default: return nlohmann::json::array();
  }
}

// One random node of the tree (objects and arrays included).
nlohmann::json* random_node(nlohmann::json& j, std::mt19937_64& rng) {
  nlohmann::json* at = &j;
  while ((at->is_object() || at->is_array()) && !at->empty() && rng() % 3 != 0) {
    auto it = at->begin();
    std::advance(it, static_cast<long>(rng() % at->size()));
    at = &*it;
  }
  return at;
}

void mutate(nlohmann::json& j, std::mt19937_64& rng) {
  nlohmann::json* node = random_node(j, rng);
  switch (rng() % 5) {
    case 0: *node = random_value(rng); break;  // change a value's type or range
    case 1:                                    // drop a key
      if (node->is_object() && !node->empty()) {
        auto it = node->begin();
        std::advance(it, static_cast<long>(rng() % node->size()));
        node->erase(it);
      }
      break;
    case 2:  // add a key: misspelt or unknown
      if (node->is_object()) {
        std::string key = node->empty() ? std::string("x") : node->begin().key();
        key[rng() % key.size()] = static_cast<char>('a' + rng() % 26);
        (*node)[key] = random_value(rng);
      }
      break;
    case 3:  // scale a number, keeping it a number
      if (node->is_number()) *node = node->get<double>() * std::ldexp(1.0, static_cast<int>(rng() % 200) - 100);
      break;
    default:  // resize an array
      if (node->is_array()) {
        if (rng() % 2 && !node->empty()) node->erase(node->size() - 1);
        else node->push_back(random_value(rng));
      }
      break;
  }
}

// Byte-level damage to the text, for the JSON parser itself.
std::string damage(std::string text, std::mt19937_64& rng) {
  static const char alphabet[] = "{}[]\",:.-+eE0123456789 \n\t/*\\tnulfalsetrue#\x01\xff";
  const int edits = 1 + static_cast<int>(rng() % 4);
  for (int e = 0; e < edits && !text.empty(); ++e) {
    const std::size_t at = rng() % text.size();
    switch (rng() % 4) {
      case 0: text[at] = alphabet[rng() % (sizeof alphabet - 1)]; break;
      case 1: text.insert(at, 1, alphabet[rng() % (sizeof alphabet - 1)]); break;
      case 2: text.erase(at, 1 + rng() % 8); break;
      default: text.resize(at); break;  // truncated
    }
  }
  return text;
}

TEST(Fuzz, ConfigParserNeverCrashesOnMutatedConfigs) {
  const fs::path dir = scratch("config");
  { std::ofstream(dir / "p.csv") << "x,y,z,ux,uy,uz\n0.05,0.05,0.05,0,0,1\n"; }
  std::mt19937_64 rng(12345);
  int parsed = 0, rejected = 0;
  for (int round = 0; round < 3000; ++round) {
    std::string base = kConfigs[round % std::size(kConfigs)];
    const auto csv = base.find("CSV_FILE");
    if (csv != std::string::npos) base.replace(csv, 8, (dir / "p.csv").string());
    // A fresh name per round: rewriting one file in place makes ext4 flush it at every close.
    const fs::path file = dir / ("c" + std::to_string(round) + ".json");
    std::string text;
    if (round % 3 == 2) {
      text = damage(base, rng);
    } else {
      nlohmann::json j = nlohmann::json::parse(base);
      const int mutations = 1 + static_cast<int>(rng() % 3);
      for (int m = 0; m < mutations; ++m) mutate(j, rng);
      text = j.dump();
    }
    { std::ofstream(file, std::ios::binary) << text; }
    try {
      const Config c = load_config(file);
      ++parsed;
      // What parses is usable: the numbers the run divides by are positive and finite.
      EXPECT_GT(c.box_m.minCoeff(), 0.0) << text;
      if (c.has_particles) EXPECT_GT(c.dem.dt_s, 0.0) << text;
      EXPECT_TRUE(std::isfinite(c.end_time_s)) << text;
    } catch (const ConfigError& e) {
      ++rejected;
      EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << "one line: " << e.what();
    } catch (const std::exception& e) {
      ADD_FAILURE() << "not a ConfigError: " << e.what() << "\n" << text;
    }
  }
  // Both outcomes occur: the mutations are neither all harmless nor all fatal.
  EXPECT_GT(parsed, 100);
  EXPECT_GT(rejected, 1000);
  fs::remove_all(dir);
}

TEST(Fuzz, CsvReaderNeverCrashesOnMutatedFiles) {
  const fs::path dir = scratch("csv");
  const Spherocylinder shape = Spherocylinder::from_length_width(0.012, 0.003, 1297.0);
  const std::string bases[] = {
      "# rods\nx,y,z,ux,uy,uz,vx,vy,vz,wx,wy,wz\n0.02,0.05,0.05,0,0,2,1,0,0,0,0,0\n0.08,0.05,0.05,1,0,0,-1,0,0,0,5,0\n",
      "x,y,z,ux,uy,uz\n0.01,0.02,0.03,1,1,1\n0.04,0.05,0.06,-1,0,1e-3\n\n# end\n",
      "ux,uy,uz,x,y,z,wx,wy,wz\r\n1,0,0,0.05,0.05,0.05,1,2,3\r\n",
  };
  static const char alphabet[] = ",\n\r#.-+eE0123456789 xyzuvwnaif\t";
  std::mt19937_64 rng(777);
  int parsed = 0, rejected = 0;
  for (int round = 0; round < 3000; ++round) {
    std::string text = bases[round % std::size(bases)];
    const int edits = 1 + static_cast<int>(rng() % 5);
    for (int e = 0; e < edits && !text.empty(); ++e) {
      const std::size_t at = rng() % text.size();
      switch (rng() % 6) {
        case 0: text[at] = alphabet[rng() % (sizeof alphabet - 1)]; break;
        case 1: text.insert(at, 1, alphabet[rng() % (sizeof alphabet - 1)]); break;
        case 2: text.erase(at, 1 + rng() % 6); break;
        case 3: text.resize(at); break;
        case 4: text.insert(at, rng() % 2 ? "1e400" : "nan"); break;
        default: {  // duplicate a line
          const std::size_t begin = text.rfind('\n', at), end = text.find('\n', at);
          const std::size_t b = begin == std::string::npos ? 0 : begin + 1;
          text.insert(b, text.substr(b, (end == std::string::npos ? text.size() : end + 1) - b));
        }
      }
    }
    const fs::path file = dir / ("p" + std::to_string(round) + ".csv");
    { std::ofstream(file, std::ios::binary) << text; }
    try {
      const ParticleState p = read_particle_csv(file, shape);
      ++parsed;
      ASSERT_GT(p.size(), 0u);
      for (std::size_t i = 0; i < p.size(); ++i) {
        EXPECT_TRUE(p.position[i].allFinite() && p.velocity[i].allFinite() && p.angular_momentum[i].allFinite()) << text;
        EXPECT_NEAR(p.orientation[i].norm(), 1.0, 1e-12) << text;
      }
    } catch (const std::runtime_error& e) {
      ++rejected;
      EXPECT_EQ(std::string(e.what()).find(file.string()), 0u) << "names the file: " << e.what();
    } catch (const std::exception& e) {
      ADD_FAILURE() << "not a runtime_error: " << e.what() << "\n" << text;
    }
  }
  EXPECT_GT(parsed, 100);
  EXPECT_GT(rejected, 1000);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace fluidbed
