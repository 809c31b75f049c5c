#include "model/pose_util.h"

#include "model/number_format.h"

#include <algorithm>
#include <charconv>
#include <cmath>

namespace apverify::model::internal {

Eigen::Matrix3d RotationFromRpy(const Eigen::Vector3d& rpy) {
  return (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Vector3d RpyFromRotation(const Eigen::Matrix3d& R) {
  // R(2,0) = -sin(pitch); R(2,1) = cos(pitch) sin(roll), R(2,2) = cos(pitch) cos(roll);
  // R(1,0) = cos(pitch) sin(yaw), R(0,0) = cos(pitch) cos(yaw).
  const double s = std::clamp(-R(2, 0), -1.0, 1.0);
  const double c = std::hypot(R(0, 0), R(1, 0));
  const double pitch = std::atan2(s, c);
  if (c < 1e-12) {
    // Gimbal lock: only yaw - roll (or yaw + roll) is defined; take roll = 0.
    return Eigen::Vector3d(0, pitch, std::atan2(-R(0, 1), R(1, 1)));
  }
  return Eigen::Vector3d(std::atan2(R(2, 1), R(2, 2)), pitch, std::atan2(R(1, 0), R(0, 0)));
}

Eigen::Isometry3d PoseFromXyzRpy(const Eigen::Vector3d& xyz, const Eigen::Vector3d& rpy) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = RotationFromRpy(rpy);
  X.translation() = xyz;
  return X;
}

std::string FormatVector(const Eigen::Vector3d& v, const char* separator) {
  return FormatNumber(v.x()) + separator + FormatNumber(v.y()) + separator + FormatNumber(v.z());
}

}  // namespace apverify::model::internal
