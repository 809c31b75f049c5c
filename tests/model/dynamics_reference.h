#pragma once
// The dynamics of RobotModel as they were before they were fused and trimmed
// for speed (model/robot_dynamics.cc): every link's kinematics on every call,
// the mass matrix from 3xN Jacobians with Eigen's dynamic-size products, each
// term on its own. The tests hold the model's M, g, c, poses and velocities
// to these bit for bit, so a faster dynamics leaves every run unchanged.
#include <Eigen/Core>

#include "model/robot_model.h"

namespace apverify::model {

struct DynamicsReference {
  static void SetState(const RobotModel& m, const Eigen::Ref<const Eigen::VectorXd>& q,
                       const Eigen::Ref<const Eigen::VectorXd>& qdot, ModelData* data);
  static void CalcMassMatrix(const RobotModel& m, const ModelData& data, Eigen::MatrixXd* M);
  static void CalcGravityCompensation(const RobotModel& m, const ModelData& data,
                                      Eigen::VectorXd* g);
  static void CalcBiasForces(const RobotModel& m, const ModelData& data, Eigen::VectorXd* c);
  /// The data's poses, velocities and joint axes, for comparisons.
  static const std::vector<Eigen::Isometry3d>& Poses(const ModelData& d) { return d.X_WB_; }
  static const std::vector<Eigen::Vector3d>& AngularVelocities(const ModelData& d) {
    return d.w_WB_;
  }
  static const std::vector<Eigen::Vector3d>& OriginVelocities(const ModelData& d) {
    return d.v_WBo_;
  }
  static const std::vector<Eigen::Vector3d>& Axes(const ModelData& d) { return d.axis_W_; }
  static const std::vector<Eigen::Vector3d>& AxisPoints(const ModelData& d) {
    return d.origin_W_;
  }
};

}  // namespace apverify::model
