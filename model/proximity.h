#pragma once
#include <vector>

#include <Eigen/Core>

namespace apverify::model {

/// One collision pair (i, j) at a configuration, with what the safety modules
/// need of it (paper eq. 4).
struct PairProximity {
  int body_i{-1}, body_j{-1};  ///< indices into the model's bodies
  double distance{0};          ///< d_ij [m]
  Eigen::Vector3d p_Wi{Eigen::Vector3d::Zero()};  ///< p_ij, closest point on body i, world [m]
  Eigen::Vector3d p_Wj{Eigen::Vector3d::Zero()};  ///< p_ji, closest point on body j, world [m]
  /// e_ij = (p_ij - p_ji) / |p_ij - p_ji| (eq. 4); e_ji = -e_ij. Zero if d_ij = 0.
  Eigen::Vector3d e_ij{Eigen::Vector3d::Zero()};
  /// J_ij and J_ji (eq. 4): 3xN Jacobians of p_ij and p_ji held fixed on their
  /// bodies, world frame [m per unit of q].
  Eigen::Matrix3Xd J_i, J_j;
};

/// Distances of the collision pairs P_c at one configuration. Sized once by
/// the model; filling it again does not allocate.
struct Proximity {
  /// The globally closest pair (eq. 5): d* = closest.distance, p_1* = p_Wi,
  /// p_2* = p_Wj, e_1* = e_ij, e_2* = -e_ij, J_1* = J_i, J_2* = J_j.
  PairProximity closest;
  /// Every pair with d_ij <= the query's cutoff; only the first num_within
  /// entries are valid (the vector keeps its capacity between queries).
  std::vector<PairProximity> within;
  int num_within{0};
};

}  // namespace apverify::model
