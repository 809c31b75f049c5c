// RobotModel's forward dynamics for the fast plant: the chain compiled in the
// constructor (model/chain_dynamics.h), on the data's workspace.
#include <stdexcept>
#include <string>

#include "model/robot_model.h"

namespace apverify::model {
namespace {

void CheckSizes(const char* what, Eigen::Index q, Eigen::Index qdot, Eigen::Index tau, int n) {
  if (q != n || qdot != n || tau != n)
    throw std::invalid_argument(std::string("RobotModel::") + what + ": q, qdot and tau have " +
                                std::to_string(q) + ", " + std::to_string(qdot) + " and " +
                                std::to_string(tau) + " entries; the model has " +
                                std::to_string(n) + " dofs");
}

}  // namespace

void RobotModel::CalcForwardDynamics(const Eigen::Ref<const Eigen::VectorXd>& q,
                                     const Eigen::Ref<const Eigen::VectorXd>& qdot,
                                     const Eigen::Ref<const Eigen::VectorXd>& tau,
                                     ModelData* data, Eigen::VectorXd* qddot) const {
  CheckSizes("CalcForwardDynamics", q.size(), qdot.size(), tau.size(), num_dofs());
  chain_.ForwardDynamics(q.data(), qdot.data(), tau.data(), &data->chain_, qddot);
}

}  // namespace apverify::model
