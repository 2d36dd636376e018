#include "fluidbed/run/config.hpp"

#include <string>

namespace fluidbed {

AnalysisConfig parse_analysis_config(const ConfigReader& a, const Vec3& box_m) {
  AnalysisConfig out;
  out.enabled = a.boolean("enabled", out.enabled);
  out.from_s = a.non_negative("from", out.from_s);
  if (a.has("to")) {
    out.to_s = a.positive("to");
    if (*out.to_s <= out.from_s) a.fail("to", "must be greater than analysis.from (" + std::to_string(out.from_s) + " s)");
  }
  if (!a.has("heights")) {
    // The paper's heights are defaults for the paper's column: in a lower box only those inside
    // it are taken (the mid-height if none), so a small test case needs no analysis block.
    std::vector<double> inside;
    for (double z : out.heights_m) {
      if (z < box_m.z()) inside.push_back(z);
    }
    out.heights_m = inside.empty() ? std::vector<double>{0.5 * box_m.z()} : inside;
  }
  out.heights_m = a.number_list("heights", out.heights_m);
  for (double z : out.heights_m) {
    if (!(z > 0.0 && z < box_m.z())) {
      a.fail("heights", "every height must lie inside the box, 0 < z < " + std::to_string(box_m.z()) + " m; got " +
                            std::to_string(z));
    }
  }
  const std::vector<double> row = a.numbers("row_y", 2, {0.5 * box_m.y(), 0.6 * box_m.y()});
  if (!(row[0] >= 0.0 && row[1] <= box_m.y() && row[0] < row[1])) {
    a.fail("row_y", "expected [y_min, y_max] with 0 <= y_min < y_max <= " + std::to_string(box_m.y()) + " m");
  }
  out.row_y_min_m = row[0];
  out.row_y_max_m = row[1];
  out.sample_interval_s = a.non_negative("sample_interval", out.sample_interval_s);
  out.block_s = a.positive("block", out.block_s);
  a.reject_unknown_keys();
  return out;
}

}  // namespace fluidbed
