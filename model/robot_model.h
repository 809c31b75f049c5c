#pragma once
#include <algorithm>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "geometry/collision_world.h"
#include "model/chain_dynamics.h"
#include "model/description.h"
#include "model/proximity.h"

namespace apverify::model {

/// A degree of freedom: a revolute or prismatic joint of the description.
struct Dof {
  std::string name;
  JointType type{JointType::kRevolute};
  int joint{-1};        ///< index into description().joints
  int body{-1};         ///< the child body it moves (index into description().bodies)
  double lower{0}, upper{0};  ///< position limits [rad] or [m]
  double effort{0};     ///< actuator limit [N m] or [N]
  double damping{0};    ///< viscous damping
  double stop_stiffness{0};    ///< end stops' k [N m/rad or N/m] (defaults applied)
  double stop_dissipation{0};  ///< end stops' d [s/rad or s/m] (defaults applied)
};

class ModelData;
struct SimbodyAccess;
struct SimbodySystem;

/// A fixed-base multibody model built from a description, with gravity. It is
/// constant once built (the model/data split of Pinocchio, Drake and Simbody):
/// every state-dependent quantity is computed into a ModelData that the
/// caller owns, so one model can serve several threads.
class RobotModel {
 public:
  /// Builds the Simbody system and the collision world of `description`,
  /// once: every plant and thread of a run shares them (model/simbody_plant.h).
  explicit RobotModel(RobotDescription description);
  ~RobotModel();
  RobotModel(const RobotModel&) = delete;
  RobotModel& operator=(const RobotModel&) = delete;

  const RobotDescription& description() const { return description_; }
  int num_dofs() const { return static_cast<int>(dofs_.size()); }
  const std::vector<Dof>& dofs() const { return dofs_; }
  int num_bodies() const { return static_cast<int>(description_.bodies.size()); }
  /// Bodies welded to the world through fixed joints only (the fixed base).
  bool is_base_body(int body) const { return base_body_[body]; }
  /// Every joint of the tree, parents first (breadth first from the root,
  /// whose entry has parent -1): what other formulations of the kinematics
  /// are built from (ChainDynamics, FrameDynamics).
  const std::vector<ChainDynamics::Joint>& joint_tree() const { return tree_; }
  /// Total mass and the mass that moves (not part of the fixed base) [kg].
  double total_mass() const;
  double moving_mass() const;
  Eigen::VectorXd lower_limits() const;
  Eigen::VectorXd upper_limits() const;
  Eigen::VectorXd effort_limits() const;

  /// The end stop's generalized force on dof k at (q, qdot) (the law of
  /// Simbody's MobilityLinearStop): 0 within [lower, upper], beyond the upper
  /// limit min(0, -k x (1 + d qdot)) with x = q - upper, below the lower
  /// max(0, -k x (1 - d qdot)) with x = q - lower [N m or N].
  /// (Inline: every stage of the fast plant asks it for every dof.)
  double CalcStopForce(int k, double q, double qdot) const {
    const Dof& d = dofs_[k];
    if (q > d.upper) {
      const double x = q - d.upper;
      return std::min(0.0, -d.stop_stiffness * x * (1 + d.stop_dissipation * qdot));
    }
    if (q < d.lower) {
      const double x = q - d.lower;
      return std::max(0.0, -d.stop_stiffness * x * (1 - d.stop_dissipation * qdot));
    }
    return 0.0;
  }
  /// How far q lies outside the joint ranges: the largest overshoot over the
  /// dofs [rad or m] (0 within every range), and the dof (-1 if none).
  double CalcRangeExcursion(const Eigen::Ref<const Eigen::VectorXd>& q, int* dof = nullptr) const;

  /// The collision pairs P_c: every pair of bodies with collision geometry,
  /// less bodies joined by a joint, pairs within the fixed base, and the
  /// pairs the description disables. Indices into bodies.
  const std::vector<std::pair<int, int>>& collision_pairs() const;
  const geometry::CollisionWorld& collision_world() const { return *world_; }

  /// A data object sized for this model (state at q = 0, qdot = 0).
  std::unique_ptr<ModelData> MakeData() const;

  /// Sets the state and computes the body poses.
  /// @throws std::invalid_argument if the sizes are not num_dofs().
  void SetState(const Eigen::Ref<const Eigen::VectorXd>& q,
                const Eigen::Ref<const Eigen::VectorXd>& qdot, ModelData* data) const;

  // The control loop's quantities (poses, M, g, c, T, Jacobians) are
  // computed by the project's own recursive kinematics in Eigen, allocation
  // free; the tests hold them against Simbody's, which integrates the plant.

  /// Mass matrix M(q) (NxN) at the data's state.
  void CalcMassMatrix(const ModelData& data, Eigen::MatrixXd* M) const;
  /// M, g and c of the data's state at once (each may be null): bit for bit
  /// what CalcMassMatrix, CalcGravityCompensation and CalcBiasForces give,
  /// sharing the bodies' Jacobians and world inertias (model/robot_dynamics.cc).
  void CalcDynamicsTerms(const ModelData& data, Eigen::MatrixXd* M, Eigen::VectorXd* g,
                         Eigen::VectorXd* c) const;
  /// M(q)^-1 computed by Simbody's O(n) operator, not by inverting M: an
  /// independent check of CalcMassMatrix (not for the control loop: it
  /// borrows a Simbody system and allocates).
  void CalcMassMatrixInverse(const ModelData& data, Eigen::MatrixXd* M_inv) const;
  /// Gravity compensation g(q) = dV_g/dq^T: the generalized forces that hold
  /// the robot still against gravity (paper eq. 22's g).
  void CalcGravityCompensation(const ModelData& data, Eigen::VectorXd* g) const;
  /// Coriolis and centrifugal generalized forces c(q, qdot), so that
  /// M qddot + c + (-tau_gravity) = tau.
  void CalcBiasForces(const ModelData& data, Eigen::VectorXd* c) const;
  /// Forward dynamics at (q, qdot), allocation free
  /// (model/chain_dynamics.h): qddot = M^-1 (tau - c - g), tau every
  /// generalized force but gravity's and the bias forces (the fast plant's),
  /// by the recursive algorithms: the kinematics, composite rigid bodies for
  /// M and Newton-Euler for c + g, then M = L D L^T. Uses the data as
  /// scratch only: its state (SetState's) is left as it was. Equal to
  /// solving with CalcDynamicsTerms' M, g, c to round-off, not bit for bit;
  /// NaN where M is not positive definite (a state that is not finite).
  /// @throws std::invalid_argument if a size is not num_dofs().
  void CalcForwardDynamics(const Eigen::Ref<const Eigen::VectorXd>& q,
                           const Eigen::Ref<const Eigen::VectorXd>& qdot,
                           const Eigen::Ref<const Eigen::VectorXd>& tau, ModelData* data,
                           Eigen::VectorXd* qddot) const;
  /// Angles near which CalcForwardDynamics on `data` takes the joints' sines
  /// and cosines from those at q_ref by angle addition (an integration
  /// step's stages: ChainDynamics::SetReference), until ClearAngleReference.
  /// @throws std::invalid_argument if q_ref's size is not num_dofs().
  void SetAngleReference(const Eigen::Ref<const Eigen::VectorXd>& q_ref, ModelData* data) const;
  /// The same with `state`'s angles (SetState's q) as q_ref, taking their
  /// sines and cosines from `state` (SetState computed them with the same
  /// libm sincos): no trigonometric call. `state` may be `data`.
  /// @throws std::invalid_argument if `state` is not sized for this model.
  void SetAngleReference(const ModelData& state, ModelData* data) const;
  void ClearAngleReference(ModelData* data) const;
  /// Kinetic energy T = 1/2 qdot^T M qdot [J].
  double CalcKineticEnergy(const ModelData& data) const;
  /// Gravitational potential V_g = -sum m_i g . p_com,i [J] (moving bodies;
  /// the base adds a constant).
  double CalcGravityPotential(const ModelData& data) const;

  /// World pose of a body at the data's state.
  const Eigen::Isometry3d& body_pose(const ModelData& data, int body) const;
  /// World position of a point fixed on a body, given in the body frame.
  Eigen::Vector3d CalcPointPosition(const ModelData& data, int body,
                                    const Eigen::Vector3d& p_BQ) const;
  /// 3xN Jacobian of a body-fixed point: d p_WQ / dq, the point held fixed
  /// on the body (paper eq. 4's body-point Jacobian). `p_WQ` is the point's
  /// world position at the data's state. Does not allocate if J is sized.
  void CalcPointJacobian(const ModelData& data, int body, const Eigen::Vector3d& p_WQ,
                         Eigen::Matrix3Xd* J) const;

  /// Distances of the collision pairs at the data's state, with the closest
  /// points' unit vectors and Jacobians: d* and its pair, and every pair
  /// within `cutoff` [m].
  void CalcProximity(ModelData* data, double cutoff, geometry::Backend backend,
                     Proximity* out) const;
  /// A Proximity sized for this model.
  Proximity MakeProximity() const;

 private:
  friend struct SimbodyAccess;  // model/simbody_access.h
  friend struct DynamicsReference;  // the tests' reference dynamics
  struct Impl;
  std::unique_ptr<SimbodySystem> BuildSimbody() const;
  RobotDescription description_;
  std::vector<Dof> dofs_;
  std::vector<bool> base_body_;
  std::vector<std::vector<int>> body_dofs_;  // dofs that move each body
  // The bodies in topological order (parents first), with what the
  // kinematics and dynamics of the control loop need of them.
  struct Link {
    int body{-1}, parent{-1};   // parent -1: the root, welded to the world
    int dof{-1};                // -1 for a fixed joint
    int joint{-1};              // index into description().joints (-1 for the root)
    JointType type{JointType::kFixed};
    Eigen::Isometry3d X_PJ{Eigen::Isometry3d::Identity()};  // joint frame in the parent
    Eigen::Vector3d axis{Eigen::Vector3d::UnitZ()};          // in the joint (= child) frame
  };
  std::vector<Link> links_;
  std::vector<ChainDynamics::Joint> tree_;  // links_ as ChainDynamics takes them
  // The links of the fixed base (the root and what is welded to it) have
  // constant poses, velocities and bias accelerations: MakeData computes
  // them once, and the state-dependent computations run over these only.
  std::vector<int> moving_links_;   // indices into links_, parents first
  std::vector<int> moving_bodies_;  // bodies not of the fixed base, in index order
  // Forward kinematics of one link into the data (parents first).
  void LinkKinematics(const Link& l, const Eigen::Ref<const Eigen::VectorXd>& q,
                      const Eigen::Ref<const Eigen::VectorXd>& qdot, ModelData* data) const;
  // The bias accelerations (acc_, alpha_ of the data) of one link.
  void LinkBiasAcceleration(const Link& l, const ModelData& data) const;
  // The dofs' bodies compiled for the recursive algorithms.
  ChainDynamics chain_;
  std::vector<std::pair<int, int>> pairs_;
  std::unique_ptr<geometry::CollisionWorld> world_;
  std::unique_ptr<Impl> impl_;
};

/// State-dependent working data of a RobotModel.
class ModelData {
 public:
  const Eigen::VectorXd& q() const { return q_; }
  const Eigen::VectorXd& qdot() const { return qdot_; }
  /// Whether CalcProximity's fast-tier queries on this data start GJK warm
  /// (geometry::QueryResult::warm_start; off unless turned on: a control
  /// loop's own data, queried tick after tick).
  void set_warm_start(bool on) { query_.warm_start = on; }

 private:
  friend class RobotModel;
  friend struct DynamicsReference;
  ModelData() = default;
  Eigen::VectorXd q_, qdot_;
  std::vector<Eigen::Isometry3d> X_WB_;
  geometry::QueryResult query_;
  // Per dof: the joint's world axis and a point on it, at the current state.
  std::vector<Eigen::Vector3d> axis_W_, origin_W_;
  // Per dof: sin q and cos q of a revolute dof (0 and 1 for a prismatic one).
  std::vector<double> sin_q_, cos_q_;
  // Per body: angular velocity and the velocity of its origin, world frame.
  std::vector<Eigen::Vector3d> w_WB_, v_WBo_;
  // Scratch of the dynamics, per dof of one body: the columns of its centre
  // of mass's Jacobian and I_W times those of its rotation's.
  mutable std::vector<Eigen::Vector3d> jv_, ijw_;
  mutable Eigen::Matrix3Xd acc_, alpha_;  // per body: bias accelerations
  // Scratch of CalcForwardDynamics.
  mutable ChainDynamics::Workspace chain_;
};

}  // namespace apverify::model
