#pragma once
// Internal to apverify_model: URDF's xyz/rpy poses as Eigen isometries, and
// numbers written so that they read back to the same double.
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace apverify::model::internal {

/// R = Rz(yaw) Ry(pitch) Rx(roll): URDF's fixed-axis roll, pitch, yaw.
Eigen::Matrix3d RotationFromRpy(const Eigen::Vector3d& rpy);
/// The rpy of a rotation, inverse of RotationFromRpy (pitch in [-pi/2, pi/2];
/// at pitch = +-pi/2 the roll is set to 0).
Eigen::Vector3d RpyFromRotation(const Eigen::Matrix3d& R);
Eigen::Isometry3d PoseFromXyzRpy(const Eigen::Vector3d& xyz, const Eigen::Vector3d& rpy);

/// "x y z" (URDF), each number as model::FormatNumber writes it.
std::string FormatVector(const Eigen::Vector3d& v, const char* separator = " ");

}  // namespace apverify::model::internal
