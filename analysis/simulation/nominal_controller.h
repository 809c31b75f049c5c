#pragma once
#include <memory>

#include <Eigen/Core>

#include "analysis/simulation/trajectory.h"
#include "model/robot_model.h"

namespace apverify::analysis {

/// What a nominal controller sees at a control tick: the state and the
/// dynamics terms the simulator has already computed there.
struct ControlContext {
  double t;                    ///< [s]
  const Eigen::VectorXd& q;    ///< [rad or m]
  const Eigen::VectorXd& qdot;
  const Eigen::MatrixXd& M;    ///< mass matrix M(q)
  const Eigen::VectorXd& g;    ///< gravity compensation dV_g/dq^T
  const Eigen::VectorXd& c;    ///< Coriolis and centrifugal forces c(q, qdot)
  const model::RobotModel& model;
  const model::ModelData& data;  ///< set to (q, qdot)
};

/// The controller C of the paper's Fig. 1: reference and state to the
/// nominal command f_o. Compute allocates nothing.
class NominalController {
 public:
  virtual ~NominalController() = default;
  /// The nominal generalized forces f_o (size N) [N m or N].
  virtual void Compute(const ControlContext& ctx, Eigen::VectorXd* f_o) = 0;
  /// For controllers that track a point: its world position and its
  /// reference at ctx.t. Returns false for controllers that track none.
  virtual bool TrackedPoint(const ControlContext& ctx, Eigen::Vector3d* p_W,
                            Eigen::Vector3d* p_ref) const {
    return false;
  }
  /// Controllers are cloned per simulation (each holds scratch buffers).
  virtual std::unique_ptr<NominalController> Clone() const = 0;
};

/// (a) The paper's controller: tracks the world position of a body point (the
/// shovel's) with PD feedback plus an inverse-dynamics feedforward. The task
/// acceleration a = p_ref'' + Kp (p_ref - p) + Kd (p_ref' - p') is mapped to
/// joint accelerations by a damped least-squares inverse of the point
/// Jacobian, a null-space PD holds a posture, and
/// f_o = M qddot_des + c + g.
struct TaskPdParams {
  int body{-1};                                  ///< index of the body carrying the point
  Eigen::Vector3d p_B{Eigen::Vector3d::Zero()};  ///< the point in the body frame [m]
  Trajectory reference;                          ///< world position of the point [m]
  Eigen::Vector3d kp{Eigen::Vector3d::Constant(16)};  ///< [1/s^2] per world axis
  Eigen::Vector3d kd{Eigen::Vector3d::Constant(8)};   ///< [1/s]
  Eigen::VectorXd posture;   ///< null-space target q (size N; empty: hold the initial q)
  double null_kp{4};         ///< [1/s^2]
  double null_kd{4};         ///< [1/s]
  double dls_damping{0.05};  ///< damping of the least-squares inverse [m]
};
std::unique_ptr<NominalController> MakeTaskPdController(const TaskPdParams& params,
                                                        int num_dofs);

/// (b) Joint-space PD around a joint reference, with gravity compensation:
/// f_o = Kp (q_ref - q) + Kd (q_ref' - qdot) + g.
struct JointPdParams {
  Trajectory reference;  ///< q_ref(t), size N
  Eigen::VectorXd kp;    ///< [N m/rad or N/m], size N
  Eigen::VectorXd kd;    ///< [N m s/rad or N s/m], size N
  bool gravity_compensation{true};
};
std::unique_ptr<NominalController> MakeJointPdController(const JointPdParams& params);

/// (c) An open-loop schedule of generalized forces f_o(t) (what a falsifier
/// drives).
std::unique_ptr<NominalController> MakeTorqueScheduleController(Trajectory schedule);

}  // namespace apverify::analysis
