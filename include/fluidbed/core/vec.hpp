#pragma once
// Small fixed-size types shared by every module. All quantities are SI.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <sstream>
#include <string>

namespace fluidbed {
using Vec3 = Eigen::Vector3d;
using Quat = Eigen::Quaterniond;
using Mat3 = Eigen::Matrix3d;

// "(x, y, z)" with 6 significant digits, for messages.
inline std::string vec_text(const Vec3& v) {
  std::ostringstream os;
  os << "(" << v.x() << ", " << v.y() << ", " << v.z() << ")";
  return os.str();
}
}  // namespace fluidbed
