#pragma once
// Internal to apverify_model: the mass properties of rigid parts welded into
// one body (URDF links folded together).
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace apverify::model::internal {

/// A rigid part: its mass [kg], centre of mass [m] and inertia about it
/// [kg m^2] in its own frame L, which sits at X_BL in the body frame B.
struct PlacedMass {
  double mass{0};
  Eigen::Vector3d com{Eigen::Vector3d::Zero()};
  Eigen::Matrix3d inertia_com{Eigen::Matrix3d::Zero()};
  Eigen::Isometry3d X_BL{Eigen::Isometry3d::Identity()};
};

/// The parts as one: total mass, centre of mass in B and inertia about it in
/// B's axes (parallel axis theorem), symmetric. One part at X_BL = identity
/// is copied exactly. No parts, or no mass: all zero.
PlacedMass CombineMasses(const std::vector<PlacedMass>& parts);

}  // namespace apverify::model::internal
