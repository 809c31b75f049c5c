// The body-frame terms (model/frame_dynamics.h): the non-template part, and
// the templates (frame_dynamics_impl.h) instantiated for double and for
// Interval. Compiled with -frounding-math (model/CMakeLists.txt): the
// Interval instantiation's operations round outward.
#include "model/frame_dynamics.h"

#include <cmath>
#include <stdexcept>

#include "model/frame_dynamics_impl.h"
#include "model/interval.h"

namespace apverify::model {

FrameDynamics::FrameDynamics(const RobotModel& model)
    : gravity_(model.description().gravity), num_dofs_(model.num_dofs()) {
  const auto& tree = model.joint_tree();
  const auto& descr = model.description().bodies;
  body_index_.assign(descr.size(), -1);
  for (const Dof& d : model.dofs()) dof_revolute_.push_back(d.type == JointType::kRevolute);
  // The fixed base's poses in the world (parents first).
  std::vector<Eigen::Isometry3d> X_W(descr.size(), Eigen::Isometry3d::Identity());
  for (const ChainDynamics::Joint& j : tree) {
    if (j.parent < 0) continue;
    const bool parent_moves = !model.is_base_body(j.parent);
    if (model.is_base_body(j.body)) {
      X_W[j.body] = X_W[j.parent] * j.X_PJ;
      continue;
    }
    Body b;
    b.body = j.body;
    b.parent = parent_moves ? body_index_[j.parent] : -1;
    b.dof = j.dof;
    b.revolute = j.type == JointType::kRevolute;
    const Eigen::Isometry3d X_PJ = parent_moves ? j.X_PJ : X_W[j.parent] * j.X_PJ;
    b.R_PJ = X_PJ.linear();
    b.p_PJ = X_PJ.translation();
    b.axis = j.axis;
    const BodyDescription& bd = descr[j.body];
    b.mass = bd.mass;
    b.com = bd.com;
    b.inertia = bd.inertia_com;
    if (b.parent >= 0) b.chain = bodies_[b.parent].chain;
    if (b.dof >= 0) b.chain.push_back(b.dof);
    for (const auto& piece : bd.collision)
      for (const Eigen::Vector3d& v : piece.vertices()) b.points.push_back(v);
    body_index_[j.body] = static_cast<int>(bodies_.size());
    bodies_.push_back(std::move(b));
  }
}

int FrameDynamics::FindBody(int body) const {
  return body >= 0 && body < static_cast<int>(body_index_.size()) ? body_index_[body] : -1;
}

FrameDynamics::Joints<double> FrameDynamics::JointsAt(
    const Eigen::Ref<const Eigen::VectorXd>& q) const {
  if (q.size() != num_dofs_) throw std::invalid_argument("FrameDynamics::JointsAt: q's size");
  Joints<double> j;
  j.sin.resize(num_dofs_);
  j.cos.resize(num_dofs_);
  j.q.resize(num_dofs_);
  for (int k = 0; k < num_dofs_; ++k) {
    j.sin[k] = std::sin(q[k]);
    j.cos[k] = std::cos(q[k]);
    j.q[k] = q[k];
  }
  return j;
}

APVERIFY_FRAME_DYNAMICS(double)
APVERIFY_FRAME_DYNAMICS(Interval)

}  // namespace apverify::model
