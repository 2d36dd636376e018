// The balance behind `fluidbed expansion` (post/homogeneous_expansion): the void fraction at which
// the drag closure carries a homogeneous bed's buoyant weight, <F_D,z>(eps, U/eps) = eps (rho_p -
// rho_f) V g. With the rods at rest the slip is U / eps, so Re_p = eps rho d (U / eps) / mu does not
// depend on eps, nor do chi or C_D at a given angle: the drag is 1/2 rho A <C_D> eps^(offset - chi)
// (U / eps)^2 and the root has the closed form
//   eps = [rho A <C_D> U^2 / (2 (rho_p - rho_f) V g)]^(1 / (3 + chi - offset)),
// written here with the project's C_D and chi (closures/drag.hpp), to check the bisection.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <vector>

#include "fluidbed/closures/drag.hpp"
#include "fluidbed/post/homogeneous_expansion.hpp"
#include "fluidbed/run/config.hpp"
#include "fluidbed/run/simulation.hpp"

namespace fluidbed {
namespace {

namespace fs = std::filesystem;
constexpr double kPi = 3.14159265358979323846;

TEST(HomogeneousExpansion, BisectionMatchesTheClosedFormForEveryExponent) {
  const Spherocylinder rod = Spherocylinder::from_length_width(0.012, 0.003, 1297.0);
  const closures::FluidProperties water{1000.0, 1e-3};
  const double g = 9.81, d = rod.volume_equivalent_diameter(), area = 0.25 * kPi * d * d;
  // Along, across and at 45 deg to the flow: the mean C_D over the set is what the balance takes.
  const std::vector<Vec3> axes = {Vec3::UnitZ(), Vec3::UnitX(), Vec3(1, 0, 1).normalized(), Vec3(0, 1, 2).normalized()};
  for (double offset : {closures::kDiFeliceExponentOffsetPaper, closures::kDiFeliceExponentOffsetCfdem}) {
    closures::ForceModel model;
    model.voidage_exponent_offset = offset;
    for (double U : {0.02, 0.05, 0.08}) {
      const ExpansionBalance b = homogeneous_expansion_balance(U, axes, rod, water, model, g);
      const double re = water.density_kg_m3 * d * U / water.viscosity_pa_s;
      double cd = 0.0;
      for (const Vec3& u : axes) {
        cd += closures::hoelzer_sommerfeld_drag_coefficient(re, rod.sphericity(),
                                                            rod.crosswise_sphericity(std::acos(std::abs(u.z()))));
      }
      cd /= static_cast<double>(axes.size());
      const double chi = closures::di_felice_chi(re);
      const double closed = std::pow(water.density_kg_m3 * area * cd * U * U /
                                         (2.0 * (rod.density_kg_m3 - water.density_kg_m3) * rod.volume() * g),
                                     1.0 / (3.0 + chi - offset));
      // 1e-10: the bisection stops at 1e-14 in ln eps; the rest is round-off of the drag sums.
      EXPECT_NEAR(b.void_fraction / closed, 1.0, 1e-10) << "offset " << offset << ", U " << U;
      EXPECT_NEAR(b.reynolds / re, 1.0, 1e-12);
      EXPECT_NEAR(b.mean_drag_coefficient / cd, 1.0, 1e-12);
      EXPECT_GT(b.void_fraction, 0.2);
      EXPECT_LT(b.void_fraction, 1.0);
    }
  }
}

// At eps -> 1 the balance is a single rod's terminal velocity (0.2380 m/s along the flow in
// water, docs/validation.md): below it the bed is nearly dilute, at or above it there is no root.
TEST(HomogeneousExpansion, NoRootAtOrAboveTheTerminalVelocity) {
  const Spherocylinder rod = Spherocylinder::from_length_width(0.012, 0.003, 1297.0);
  const closures::FluidProperties water{1000.0, 1e-3};
  const std::vector<Vec3> vertical = {Vec3::UnitZ()};
  const ExpansionBalance below = homogeneous_expansion_balance(0.23, vertical, rod, water, {}, 9.81);
  EXPECT_GT(below.void_fraction, 0.98);
  EXPECT_LT(below.void_fraction, 1.0);
  EXPECT_TRUE(std::isnan(homogeneous_expansion_balance(0.25, vertical, rod, water, {}, 9.81).void_fraction));
  EXPECT_THROW(homogeneous_expansion_balance(0.0, vertical, rod, water, {}, 9.81), std::invalid_argument);
  EXPECT_THROW(homogeneous_expansion_balance(0.1, {}, rod, water, {}, 9.81), std::invalid_argument);
}

// A small version of the liquid-fluidization check (docs/validation.md): 300 rods in the 4.5 cm
// column and on the cells of configs/validation/liquid_fluidization.json, water-like fluid,
// U = 0.04 m/s, 1-chi (inside 0.035-0.045 m/s, where the full-size bed expands homogeneously; above
// that it circulates). The rods start at random (not settled) in the lowest 5 cm at eps 0.77
// (random insertion packs no denser), looser than the balance's 0.65, so the bed only has to
// contract 1.7 cm instead of expanding from packed (about 5 s). The bed's void fraction from the
// rod count and the bed height (2 x the mean centre height) is compared with the balance for the
// rods' own axes, averaged over 1.5-3 s. The full check's middle-cell measure is not used: this
// 3.3 cm bed has a single whole 1 cm layer in its middle half, whose mean moves by 2.7 % between
// the halves of the window. 3 %: the check's 2 % plus 1 % for the short window (the bed height's
// own standard deviation over it is 0.3 %); measured +0.2 %. About 15 s on 1 thread.
TEST(LiquidFluidization, SmallBedExpandsAsTheDragBalancePredicts) {
  const nlohmann::json j = nlohmann::json::parse(R"({
    "domain": {"size": [0.045, 0.045, 0.15]},
    "particles": {"shape": {"length": 0.012, "width": 0.003}, "density": 1297,
                  "initial": {"type": "generate", "count": 300, "seed": 5,
                              "region": {"min": [0, 0, 0], "max": [0.045, 0.045, 0.05]},
                              "settle": {"enabled": false}}},
    "dem": {"dt": 1e-5},
    "gas": {"enabled": true, "cells": [3, 3, 15], "dt": 2e-3, "density": 1000, "viscosity": 1e-3,
            "side_walls": "free_slip", "inlet_velocity": 0.04},
    "coupling": {"lift": "none", "drag_voidage_exponent": "1-chi"},
    "analysis": {"enabled": false},
    "time": {"end": 3.0},
    "output": {"snapshot_interval": 0.05, "timeseries_interval": 0.01, "checkpoint_interval": 0}
  })");
  const fs::path out = fs::temp_directory_path() / ("fluidbed_liquid_" + std::to_string(::getpid()));
  fs::remove_all(out);
  RunOptions options;
  options.output_dir = out;
  std::ostringstream log;
  options.log = &log;
  run_simulation(parse_config(j, out.string()), options);
  ExpansionOptions o;
  o.from_s = 1.5;
  const ExpansionRun r = measure_expansion(out, "small", o);
  const double diff = r.eps_from_height.mean / r.eps_predicted.mean - 1.0;
  std::cout << "eps from N and H " << r.eps_from_height.mean << " +- " << r.eps_from_height.std_dev
            << ", middle cells " << r.eps_middle.mean << ", predicted " << r.eps_predicted.mean << " ("
            << 100.0 * diff << " %), halves " << r.eps_middle_first_half << " / " << r.eps_middle_second_half << "\n";
  EXPECT_NEAR(diff, 0.0, 0.03);
  // The homogeneity measures that decide whether the full check applies: this bed neither
  // circulates (column means of v_z below the 1 cm/s of scripts/validation/liquid_fluidization.py)
  // nor sits still (the rods' own v_z fluctuates by millimetres per second); the batch-means error
  // of the middle-cell difference exists (31 snapshots make 4 batches).
  std::cout << "column v_z rms " << r.column_rod_vz_rms_m_s << " m/s, rods' v_z std " << r.rod_vz_std_m_s
            << " m/s, layer spread " << r.layer_eps_spread << ", difference SE " << r.relative_difference_se << "\n";
  EXPECT_LT(r.column_rod_vz_rms_m_s, 0.01);
  EXPECT_GT(r.rod_vz_std_m_s, 1e-4);
  EXPECT_GE(r.batches, 4u);
  EXPECT_GT(r.relative_difference_se, 0.0);
  EXPECT_LT(r.relative_difference_se, 0.05);
  fs::remove_all(out);
}

}  // namespace
}  // namespace fluidbed
