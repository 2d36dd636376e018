#pragma once
// Small fixed-size types shared by every module. All quantities are SI.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace fluidbed {
using Vec3 = Eigen::Vector3d;
using Quat = Eigen::Quaterniond;
using Mat3 = Eigen::Matrix3d;
}  // namespace fluidbed
