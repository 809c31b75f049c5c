// RobotModel's forward dynamics for the fast plant: the chain compiled in the
// constructor (model/chain_dynamics.h), on the data's workspace.
#include <stdexcept>
#include <string>

#include "model/robot_model.h"

namespace apverify::model {

void RobotModel::CalcForwardDynamics(const Eigen::Ref<const Eigen::VectorXd>& q,
                                     const Eigen::Ref<const Eigen::VectorXd>& qdot,
                                     const Eigen::Ref<const Eigen::VectorXd>& tau,
                                     ModelData* data, Eigen::VectorXd* qddot) const {
  const int n = num_dofs();
  if (q.size() != n || qdot.size() != n || tau.size() != n)
    throw std::invalid_argument("RobotModel::CalcForwardDynamics: q, qdot and tau have " +
                                std::to_string(q.size()) + ", " + std::to_string(qdot.size()) +
                                " and " + std::to_string(tau.size()) +
                                " entries; the model has " + std::to_string(n) + " dofs");
  chain_.ForwardDynamics(q.data(), qdot.data(), tau.data(), &data->chain_, qddot);
}

void RobotModel::SetAngleReference(const Eigen::Ref<const Eigen::VectorXd>& q_ref,
                                   ModelData* data) const {
  if (q_ref.size() != num_dofs())
    throw std::invalid_argument("RobotModel::SetAngleReference: q_ref has " +
                                std::to_string(q_ref.size()) + " entries; the model has " +
                                std::to_string(num_dofs()) + " dofs");
  chain_.SetReference(q_ref.data(), &data->chain_);
}

void RobotModel::SetAngleReference(const ModelData& state, ModelData* data) const {
  if (state.q_.size() != num_dofs() || state.sin_q_.size() != state.cos_q_.size() ||
      static_cast<int>(state.sin_q_.size()) != num_dofs())
    throw std::invalid_argument("RobotModel::SetAngleReference: the state's data has " +
                                std::to_string(state.q_.size()) +
                                " dofs; the model has " + std::to_string(num_dofs()) +
                                " (data made by another model)");
  chain_.SetReference(state.q_.data(), state.sin_q_.data(), state.cos_q_.data(), &data->chain_);
}

void RobotModel::ClearAngleReference(ModelData* data) const {
  ChainDynamics::ClearReference(&data->chain_);
}

}  // namespace apverify::model
