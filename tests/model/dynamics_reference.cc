// The pre-fusion dynamics of RobotModel, kept verbatim as the tests'
// reference (see dynamics_reference.h).
#include "tests/model/dynamics_reference.h"

#include <stdexcept>
#include <string>

namespace apverify::model {

void DynamicsReference::SetState(const RobotModel& m, const Eigen::Ref<const Eigen::VectorXd>& q,
                                 const Eigen::Ref<const Eigen::VectorXd>& qdot, ModelData* data) {
  const int n = m.num_dofs();
  if (q.size() != n || qdot.size() != n)
    throw std::invalid_argument("RobotModel::SetState: q has " + std::to_string(q.size()) +
                                " and qdot " + std::to_string(qdot.size()) +
                                " entries; the model has " + std::to_string(n) + " dofs");
  data->q_ = q;
  data->qdot_ = qdot;
  // Forward kinematics, parents first: X_WB = X_WP X_PJ X_JB(q), where the
  // joint moves the child about or along its axis.
  for (const RobotModel::Link& l : m.links_) {
    Eigen::Isometry3d& X = data->X_WB_[l.body];
    if (l.parent < 0) {
      X.setIdentity();
      data->w_WB_[l.body].setZero();
      data->v_WBo_[l.body].setZero();
      continue;
    }
    const Eigen::Isometry3d& X_WP = data->X_WB_[l.parent];
    X = X_WP * l.X_PJ;
    const Eigen::Vector3d& w_P = data->w_WB_[l.parent];
    const Eigen::Vector3d r = X.translation() - X_WP.translation();
    Eigen::Vector3d w = w_P;
    Eigen::Vector3d v = data->v_WBo_[l.parent] + w_P.cross(r);
    if (l.dof >= 0) {
      const double qk = q[l.dof], qdk = qdot[l.dof];
      const Eigen::Vector3d a_W = X.linear() * l.axis;
      if (l.type == JointType::kRevolute) {
        X.linear() = X.linear() * Eigen::AngleAxisd(qk, l.axis).toRotationMatrix();
        w += qdk * a_W;
      } else {
        X.translation() += qk * a_W;
        v += w_P.cross(qk * a_W) + qdk * a_W;
      }
      data->axis_W_[l.dof] = a_W;
      data->origin_W_[l.dof] = X.translation();
    }
    data->w_WB_[l.body] = w;
    data->v_WBo_[l.body] = v;
  }
}

namespace {

// The 3xN Jacobians of a body's centre of mass (Jv) and of its rotation (Jw).
void BodyJacobians(const std::vector<int>& dofs, const std::vector<Dof>& dof_info,
                   const std::vector<Eigen::Vector3d>& axis_W,
                   const std::vector<Eigen::Vector3d>& origin_W, const Eigen::Vector3d& p_Wcom,
                   Eigen::Matrix3Xd* Jv, Eigen::Matrix3Xd* Jw) {
  Jv->setZero();
  Jw->setZero();
  for (int k : dofs) {
    if (dof_info[k].type == JointType::kRevolute) {
      Jw->col(k) = axis_W[k];
      Jv->col(k) = axis_W[k].cross(p_Wcom - origin_W[k]);
    } else {
      Jv->col(k) = axis_W[k];
    }
  }
}

}  // namespace

void DynamicsReference::CalcMassMatrix(const RobotModel& m, const ModelData& data,
                                       Eigen::MatrixXd* M) {
  // M = sum over moving bodies of m Jv^T Jv + Jw^T I_W Jw (virtual work).
  const int n = m.num_dofs();
  M->resize(n, n);
  M->setZero();
  Eigen::Matrix3Xd Jv(3, n), Jw(3, n), IJw(3, n);
  for (int b = 0; b < m.num_bodies(); ++b) {
    if (m.base_body_[b]) continue;
    const BodyDescription& bd = m.description_.bodies[b];
    const Eigen::Isometry3d& X = data.X_WB_[b];
    BodyJacobians(m.body_dofs_[b], m.dofs_, data.axis_W_, data.origin_W_, X * bd.com, &Jv,
                  &Jw);
    const Eigen::Matrix3d I_W = X.linear() * bd.inertia_com * X.linear().transpose();
    IJw.noalias() = I_W * Jw;
    M->noalias() += bd.mass * Jv.transpose() * Jv;
    M->noalias() += Jw.transpose() * IJw;
  }
}

void DynamicsReference::CalcGravityCompensation(const RobotModel& m, const ModelData& data,
                                                Eigen::VectorXd* g) {
  // The generalized force of gravity is sum Jv^T m g_W; g is its negative.
  g->resize(m.num_dofs());
  g->setZero();
  for (int b = 0; b < m.num_bodies(); ++b) {
    if (m.base_body_[b]) continue;
    const BodyDescription& bd = m.description_.bodies[b];
    const Eigen::Vector3d p = data.X_WB_[b] * bd.com;
    const Eigen::Vector3d weight = bd.mass * m.description_.gravity;
    for (int k : m.body_dofs_[b]) {
      const Eigen::Vector3d col = m.dofs_[k].type == JointType::kRevolute
                                      ? Eigen::Vector3d(data.axis_W_[k].cross(p - data.origin_W_[k]))
                                      : data.axis_W_[k];
      (*g)[k] -= col.dot(weight);
    }
  }
}

void DynamicsReference::CalcBiasForces(const RobotModel& m, const ModelData& data,
                                       Eigen::VectorXd* c) {
  // c = sum over bodies of Jv^T m a_c + Jw^T (I_W alpha + w x I_W w), with the
  // accelerations a_c (centre of mass) and alpha that the velocities cause at
  // zero qddot, found parents first.
  const int n = m.num_dofs();
  c->resize(n);
  c->setZero();
  const int nb = m.num_bodies();
  // Accelerations of each body's origin and its angular acceleration, held
  // in the mutable scratch columns (3 x num_bodies) of the data.
  Eigen::Matrix3Xd& acc = data.acc_;
  Eigen::Matrix3Xd& alpha = data.alpha_;
  for (const RobotModel::Link& l : m.links_) {
    if (l.parent < 0) {
      acc.col(l.body).setZero();
      alpha.col(l.body).setZero();
      continue;
    }
    const Eigen::Vector3d& w_P = data.w_WB_[l.parent];
    const Eigen::Vector3d r = data.X_WB_[l.body].translation() - data.X_WB_[l.parent].translation();
    Eigen::Vector3d a = acc.col(l.parent) + alpha.col(l.parent).cross(r) + w_P.cross(w_P.cross(r));
    Eigen::Vector3d al = alpha.col(l.parent);
    if (l.dof >= 0) {
      const Eigen::Vector3d& a_W = data.axis_W_[l.dof];
      const double qdk = data.qdot_[l.dof];
      if (l.type == JointType::kRevolute)
        al += w_P.cross(qdk * a_W);
      else
        a += 2 * w_P.cross(qdk * a_W);
    }
    acc.col(l.body) = a;
    alpha.col(l.body) = al;
  }
  for (int b = 0; b < nb; ++b) {
    if (m.base_body_[b]) continue;
    const BodyDescription& bd = m.description_.bodies[b];
    const Eigen::Isometry3d& X = data.X_WB_[b];
    const Eigen::Vector3d rc = X.linear() * bd.com;
    const Eigen::Vector3d& w = data.w_WB_[b];
    const Eigen::Vector3d a_c = acc.col(b) + alpha.col(b).cross(rc) + w.cross(w.cross(rc));
    const Eigen::Matrix3d I_W = X.linear() * bd.inertia_com * X.linear().transpose();
    const Eigen::Vector3d F = bd.mass * a_c;
    const Eigen::Vector3d T = I_W * alpha.col(b) + w.cross(I_W * w);
    for (int k : m.body_dofs_[b]) {
      if (m.dofs_[k].type == JointType::kRevolute)
        (*c)[k] += data.axis_W_[k].cross(X * bd.com - data.origin_W_[k]).dot(F) +
                   data.axis_W_[k].dot(T);
      else
        (*c)[k] += data.axis_W_[k].dot(F);
    }
  }
}


}  // namespace apverify::model
