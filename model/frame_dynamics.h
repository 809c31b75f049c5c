#pragma once
/// @file
/// The robot's kinematics and dynamics terms in each moving body's own frame,
/// templated on the scalar: double at one configuration, or model::Interval
/// over a box of configurations (the verified enclosures of
/// analysis/bounds/). Every quantity a bound needs is a frame-independent
/// combination of vectors expressed in the frame of the body it belongs to:
/// the axes and origins of the joints that move the body, its points, the
/// gravity vector. So a joint enters only the bodies below it, through its
/// own sine and cosine, and a rotation about an axis parallel to a vector
/// leaves that vector exact (an excavator's slew about gravity: the mass
/// matrix, gravity and every speed are free of its angle, in intervals too).
///
/// The terms, for the dofs k, i, j that move a body b (its chain, root first):
///  - point Jacobian column k at p (body frame): a_k x (p - o_k) (revolute),
///    a_k (prismatic); the rotation's: a_k (revolute), 0;
///  - its derivative (the Jacobian's Hessian) d J_k / d q_i: a_i x J_k when
///    i lies above k on the chain (revolute i; 0 prismatic), a_k x J_i when i
///    is k or below it (revolute k; 0 prismatic);
///  - M = sum_b m J_c^T J_c + J_w^T I J_w (J_c at the centre of mass, I about
///    it, both in the body frame);
///  - g = -sum_b m J_c^T G_b (gravity compensation, G_b gravity in b's frame)
///    and its Jacobian dg_k/dq_i = -sum_b m G_b . dJ_c,k/dq_i;
///  - dM_ij/dq_k = sum_b m (dJ_c,i/dq_k . J_c,j + J_c,i . dJ_c,j/dq_k)
///    + dJ_w,i/dq_k . I J_w,j + J_w,i . I dJ_w,j/dq_k;
///  - c(q, qdot) = sum_ij Gamma_r,ij qdot_i qdot_j (Coriolis and centrifugal
///    forces) with Gamma_r,ij = sum_b m J_c,r . dJ_c,j/dq_i
///    + J_w,r . I dJ_w,j/dq_i + J_w,r . (J_w,i x I J_w,j).
/// tests/model/frame_dynamics_test.cc holds each against RobotModel's own
/// (Jacobians, M, g, c by its recursive algorithms) and against central
/// differences.

#include <array>
#include <type_traits>
#include <vector>

#include <Eigen/Core>

#include "model/robot_model.h"

namespace apverify::model {

/// A 3-vector of scalar S.
template <class S>
using Vec3 = std::array<S, 3>;
/// S in a context the template arguments are not deduced from (an output
/// may be passed as nullptr).
template <class S>
using NotDeduced = typename std::common_type<S>::type;

class FrameDynamics {
 public:
  /// One body that moves, with the joint that carries it.
  struct Body {
    int body{-1};       ///< index into the description's bodies
    int parent{-1};     ///< index into bodies(); -1: its parent is of the fixed base
    int dof{-1};        ///< its joint's dof; -1 for a fixed joint
    bool revolute{false};
    /// The joint frame in the parent body's frame (in the world's for a
    /// parent of the fixed base); the axis in the joint frame, unit.
    Eigen::Matrix3d R_PJ{Eigen::Matrix3d::Identity()};
    Eigen::Vector3d p_PJ{Eigen::Vector3d::Zero()};
    Eigen::Vector3d axis{Eigen::Vector3d::UnitZ()};
    double mass{0};
    Eigen::Vector3d com{Eigen::Vector3d::Zero()};
    Eigen::Matrix3d inertia{Eigen::Matrix3d::Zero()};  ///< about com, body axes
    std::vector<int> chain;  ///< the dofs that move it, root first
    /// The vertices of its collision pieces' hulls [m], body frame.
    std::vector<Eigen::Vector3d> points;
  };

  /// The joints' values: for a revolute dof its sine and cosine, for a
  /// prismatic one its position (the other entries unused).
  template <class S>
  struct Joints {
    std::vector<S> sin, cos, q;
  };

  /// The frames of one configuration (or box): per body, the axis and a
  /// point on the axis of each dof of its chain (in chain order) and
  /// gravity, all in the body's frame.
  template <class S>
  struct Frames {
    std::vector<std::vector<Vec3<S>>> axis, origin;
    std::vector<Vec3<S>> gravity;
  };

  explicit FrameDynamics(const RobotModel& model);

  int num_dofs() const { return num_dofs_; }
  const std::vector<Body>& bodies() const { return bodies_; }
  /// The position of `body` (a description index) in bodies(), -1 if it
  /// does not move.
  int FindBody(int body) const;

  /// Joints at a configuration (double).
  Joints<double> JointsAt(const Eigen::Ref<const Eigen::VectorXd>& q) const;

  template <class S>
  void CalcFrames(const Joints<S>& joints, Frames<S>* frames) const;

  /// Column c (chain order) of the Jacobian of point p (body frame) of
  /// bodies()[b], and of its rotation, in the body's frame (3 x chain).
  template <class S>
  void CalcPointJacobian(const Frames<S>& f, int b, const Vec3<S>& p,
                         std::vector<Vec3<S>>* J) const;
  template <class S>
  void CalcRotationJacobian(const Frames<S>& f, int b, std::vector<Vec3<S>>* Jw) const;
  /// H[c * m + e] = d J_c / d q_e (chain order, m = chain length) from the
  /// point Jacobian J of the same body; and the rotation's.
  template <class S>
  void CalcJacobianHessian(const Frames<S>& f, int b, const std::vector<Vec3<S>>& J,
                           std::vector<Vec3<S>>* H) const;
  template <class S>
  void CalcRotationHessian(const Frames<S>& f, int b, std::vector<Vec3<S>>* Hw) const;

  /// M (n x n, row major), g (n), dg/dq (n x n, row major: [k * n + i] =
  /// dg_k/dq_i), Gamma ([r * n * n + i * n + j], not symmetrised) and dM/dq
  /// ([k * n * n + i * n + j] = dM_ij/dq_k); any may be null.
  template <class S>
  void CalcTerms(const Frames<S>& f, std::vector<NotDeduced<S>>* M,
                 std::vector<NotDeduced<S>>* g, std::vector<NotDeduced<S>>* dg,
                 std::vector<NotDeduced<S>>* gamma,
                 std::vector<NotDeduced<S>>* dM = nullptr) const;

 private:
  bool IsRevolute(int dof) const { return dof_revolute_[dof]; }
  std::vector<Body> bodies_;
  std::vector<bool> dof_revolute_;
  std::vector<int> body_index_;  // description body -> bodies_ (-1)
  Eigen::Vector3d gravity_{Eigen::Vector3d::Zero()};
  int num_dofs_{0};
};

}  // namespace apverify::model
