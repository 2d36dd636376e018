#pragma once
// Homogeneous (bubble-free) expansion of a fluidized bed, the liquid-fluidization check of
// docs/validation.md: the void fraction at which the drag closure carries the bed's buoyant weight,
// and the void fraction a run measured, for `fluidbed expansion`.
#include <cstddef>
#include <filesystem>
#include <iosfwd>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "fluidbed/closures/particle_fluid_force.hpp"
#include "fluidbed/core/shape.hpp"
#include "fluidbed/core/vec.hpp"

namespace fluidbed {

struct ExpansionBalance {
  static constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
  double void_fraction = kNan;  // NaN when U reaches the rods' terminal velocity (no root below 1)
  double reynolds = kNan;       // eps rho d_p (U / eps) / mu = rho d_p U / mu, the same at every eps
  double chi = kNan;            // Eq. 11 at that Re
  double drag_voidage_factor = kNan;  // at the root
  double mean_drag_coefficient = kNan;  // over the axes
};

// The model-A balance of a bed that is homogeneous and at rest on average (docs/validation.md):
// the gas has 0 = -eps dp/dz - n <F_D> - eps rho_f g and a rod 0 = F_D - V dp/dz - m g on average,
// so with n V = 1 - eps the mean drag is <F_D,z> = eps (rho_p - rho_f) V g. Solved for eps by
// bisection with each rod's drag from closures::particle_fluid_force at the 1D slip U / eps along
// +z, the rod's own axis (the drag depends on the angle of attack) and eps; so the exponent,
// chi and Phi_perp are the closure's, not a copy. gravity: |g|.
ExpansionBalance homogeneous_expansion_balance(double superficial_velocity_m_s, const std::vector<Vec3>& axes,
                                               const Spherocylinder& shape, const closures::FluidProperties& fluid,
                                               const closures::ForceModel& model, double gravity_m_s2);

struct ExpansionOptions {
  std::optional<double> from_s, to_s;  // default: the second half of the run
  // The middle of the bed: the cell layers lying wholly within [zone_low, zone_high] of the mean
  // bed height, away from the distributor below and the diffuse top above.
  double zone_low = 0.25, zone_high = 0.75;
};

struct ExpansionStat {
  double mean = ExpansionBalance::kNan, std_dev = ExpansionBalance::kNan;  // over the snapshots (population)
};

struct ExpansionRun {
  std::string label;
  std::filesystem::path run_dir;
  double superficial_velocity_m_s = 0.0;
  double exponent_offset = 0.0;  // the drag's eps^(offset - chi)
  std::size_t particles = 0;
  double from_s = 0.0, to_s = 0.0;
  std::size_t snapshots = 0;
  int first_layer = 0, last_layer = 0;  // the middle zone, cell layers (inclusive)
  double zone_low_m = 0.0, zone_high_m = 0.0;
  ExpansionStat bed_height_m;      // 2 x the mean centre height
  ExpansionStat eps_middle;        // mean eps_f of the zone's cells: the measured void fraction
  ExpansionStat eps_from_height;   // 1 - N V / (Lx Ly bed height)
  ExpansionStat eps_predicted;     // the balance with the axes of the zone's rods at that time
  ExpansionStat uz2;               // mean u_z^2 of the zone's rods (1/3 random)
  double eps_middle_first_half = ExpansionBalance::kNan, eps_middle_second_half = ExpansionBalance::kNan;
  double reynolds = ExpansionBalance::kNan, chi = ExpansionBalance::kNan;
  // Time-mean vertical force of the side walls and of the floor on the rods, over the bed's
  // buoyant weight (timeseries.csv; NaN without it).
  double side_wall_support = ExpansionBalance::kNan, floor_support = ExpansionBalance::kNan;
  // Is the bed as homogeneous as the balance assumes? Over the zone, from the time means of the
  // window: the rms over the grid's columns of cells of the rods' mean v_z (a steady circulation
  // shows as columns that rise and columns that fall), the standard deviation over the columns of
  // their mean eps_f, and over the zone's layers of theirs (grid-pinned dense and loose layers).
  double column_rod_vz_rms_m_s = ExpansionBalance::kNan;
  double rod_vz_std_m_s = ExpansionBalance::kNan;  // of the zone's rods about 0, over rods and snapshots
  double column_eps_spread = ExpansionBalance::kNan, layer_eps_spread = ExpansionBalance::kNan;
  // Its standard error, from batch means over the window (post/statistics: batches of at least 5
  // autocorrelation times of the measured and predicted eps series, at least 4 of them).
  double relative_difference_se = ExpansionBalance::kNan;
  double autocorrelation_time_s = ExpansionBalance::kNan, batch_s = ExpansionBalance::kNan;
  std::size_t batches = 0;
  double relative_difference() const { return eps_middle.mean / eps_predicted.mean - 1.0; }
};

// Throws std::runtime_error naming the folder and the problem (no gas, no snapshots in the
// window, a window inside the inlet ramp, a bed too shallow for a middle zone of whole layers).
ExpansionRun measure_expansion(const std::filesystem::path& run_dir, const std::string& label,
                               const ExpansionOptions& options);

std::string expansion_csv_header();
std::string expansion_csv_row(const ExpansionRun& run);
void print_expansion_table(std::ostream& os, const std::vector<ExpansionRun>& runs);

}  // namespace fluidbed
