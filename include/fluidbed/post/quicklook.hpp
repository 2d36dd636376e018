#pragma once
// `fluidbed plot SNAPSHOT.h5`: a side view (x-z) of one snapshot as a PNG, the particles drawn as
// their projected shafts coloured by v_z or by orientation, beside the y-averaged eps_f of the gas,
// so that bubbles are seen without a viewer.
#include <filesystem>
#include <optional>
#include <string>

namespace fluidbed {

enum class QuicklookColor { velocity_z, orientation };

struct QuicklookOptions {
  QuicklookColor color = QuicklookColor::velocity_z;
  std::optional<double> slab_y_min_m, slab_y_max_m;  // only particles with centre y in the slab (default: all)
  std::filesystem::path out;                         // default: the snapshot's name with .png
};

// The CSVs the script reads: particles (x, y, z, ux, uy, uz, vz, visible) and the gas field.
void write_quicklook_csv(const std::filesystem::path& snapshot, const QuicklookOptions& options,
                         const std::filesystem::path& particles_csv, const std::filesystem::path& gas_csv);

// Returns a warning (empty on success); throws std::runtime_error for an unreadable snapshot.
std::string plot_snapshot(const std::filesystem::path& snapshot, const QuicklookOptions& options);

}  // namespace fluidbed
