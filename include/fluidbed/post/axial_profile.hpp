#pragma once
// The time-mean axial solids-fraction profile of a coupled run (one regime measure): per gas cell
// layer, 1 - the cross-section mean void fraction, averaged over the snapshots in a window, and
// the height where it falls to half its dense value.
#include <filesystem>
#include <vector>

#include "fluidbed/cfd/mac_grid.hpp"
#include "fluidbed/post/statistics.hpp"

namespace fluidbed {

struct AxialProfile {
  std::vector<double> z_m;              // layer centres
  std::vector<double> solids_fraction;  // time mean per layer
  std::vector<double> standard_error;   // batch means over the snapshots
  Estimate dense_solids_fraction;       // the profile's largest value (the dense bed)
  Estimate half_height_m;               // first height above it where the profile falls to half of it
  std::size_t snapshots = 0;
};

// Snapshots whose time lies in [from_s, to_s]; batches as the plan says (from the window's first
// snapshot). Fewer than two snapshots give an empty profile.
AxialProfile axial_solids_profile(const std::vector<std::filesystem::path>& snapshots, const MacGrid& grid,
                                  double from_s, double to_s, const BatchPlan& plan);

// Where a profile sampled at z (increasing) first falls below `level` above its maximum, by
// linear interpolation between the samples; NaN if it never does.
double height_where_profile_falls_to(const std::vector<double>& z_m, const std::vector<double>& profile, double level);

}  // namespace fluidbed
