// RobotModel's dynamics for the control loop and the fast plant: M(q), g(q)
// and c(q, qdot) by the bodies' Jacobians (virtual work), allocation free.
//
// Bit for bit the same numbers as the straightforward form kept in
// tests/model/dynamics_reference.cc (every link's kinematics, 3xN Jacobians,
// Eigen's dynamic-size products), only cheaper: the fixed base's links are
// constant and skipped (MakeData computes them once), a body's Jacobian
// columns and world inertia are computed once for M, g and c, and only the
// columns of the dofs that move the body are touched (the others are exact
// zeros, and adding an exact zero to a sum that starts at +0 changes no bit).
// Every floating-point operation is kept in the order Eigen performed it:
//  * M += m Jv^T Jv (Eigen: a lazy product with the scalar factored out):
//    M_ij + m ((Jv_0i Jv_0j + Jv_1i Jv_1j) + Jv_2i Jv_2j);
//  * IJw = I_W Jw column by column, the same as the fixed-size I_W * Jw_j;
//  * M += Jw^T IJw: M_ij + ((Jw_0i IJw_0j + Jw_1i IJw_1j) + Jw_2i IJw_2j),
//    after the first term of the same body;
//  * the fixed-size 3-vector and 3x3 expressions are the same expressions.
// tests/model/dynamics_identity_test.cc holds this to the reference bit for
// bit at random states of the shipped robots.
#include <cmath>

#include "model/robot_model.h"

namespace apverify::model {

void RobotModel::LinkBiasAcceleration(const Link& l, const ModelData& data) const {
  // The accelerations of the body's origin and its angular acceleration
  // that the velocities cause at zero qddot, from its parent's.
  Eigen::Matrix3Xd& acc = data.acc_;
  Eigen::Matrix3Xd& alpha = data.alpha_;
  if (l.parent < 0) {
    acc.col(l.body).setZero();
    alpha.col(l.body).setZero();
    return;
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

void RobotModel::CalcDynamicsTerms(const ModelData& data, Eigen::MatrixXd* M, Eigen::VectorXd* g,
                                   Eigen::VectorXd* c) const {
  // M = sum over moving bodies of m Jv^T Jv + Jw^T I_W Jw; g = -sum Jv^T m g_W
  // (gravity's generalized force, negated); c = sum Jv^T m a_c + Jw^T (I_W
  // alpha + w x I_W w), with the bias accelerations a_c (centre of mass) and
  // alpha found parents first.
  const int n = num_dofs();
  if (M) {
    M->resize(n, n);
    M->setZero();
  }
  if (g) {
    g->resize(n);
    g->setZero();
  }
  if (c) {
    c->resize(n);
    c->setZero();
    for (int i : moving_links_) LinkBiasAcceleration(links_[i], data);
  }
  std::vector<Eigen::Vector3d>& jv = data.jv_;
  std::vector<Eigen::Vector3d>& ijw = data.ijw_;
  for (int b : moving_bodies_) {
    const BodyDescription& bd = description_.bodies[b];
    const Eigen::Isometry3d& X = data.X_WB_[b];
    const std::vector<int>& dofs = body_dofs_[b];
    const int nd = static_cast<int>(dofs.size());
    // Column k of the centre of mass's Jacobian: a_k x (p - o_k) for a
    // revolute dof, a_k for a prismatic one; the rotation's is a_k or 0.
    const Eigen::Vector3d p_Wcom = X * bd.com;
    for (int a = 0; a < nd; ++a) {
      const int k = dofs[a];
      if (dofs_[k].type == JointType::kRevolute)
        jv[a] = data.axis_W_[k].cross(p_Wcom - data.origin_W_[k]);
      else
        jv[a] = data.axis_W_[k];
    }
    // Initialised, not assigned: Eigen evaluates this product differently
    // when it is assigned (rows 0 and 1 of the outer product in another
    // order), and the reference initialises it.
    const Eigen::Matrix3d I_W = X.linear() * bd.inertia_com * X.linear().transpose();
    if (M) {
      for (int a = 0; a < nd; ++a)
        if (dofs_[dofs[a]].type == JointType::kRevolute) ijw[a] = I_W * data.axis_W_[dofs[a]];
      for (int a = 0; a < nd; ++a) {
        const int i = dofs[a];
        const Eigen::Vector3d& u = jv[a];
        const bool rev_i = dofs_[i].type == JointType::kRevolute;
        for (int e = 0; e < nd; ++e) {
          const int j = dofs[e];
          const Eigen::Vector3d& v = jv[e];
          double& m_ij = (*M)(i, j);
          m_ij += bd.mass * (u[0] * v[0] + u[1] * v[1] + u[2] * v[2]);
          if (rev_i && dofs_[j].type == JointType::kRevolute) {
            const Eigen::Vector3d& w = data.axis_W_[i];
            const Eigen::Vector3d& iw = ijw[e];
            m_ij += w[0] * iw[0] + w[1] * iw[1] + w[2] * iw[2];
          }
        }
      }
    }
    if (g) {
      const Eigen::Vector3d weight = bd.mass * description_.gravity;
      for (int a = 0; a < nd; ++a) (*g)[dofs[a]] -= jv[a].dot(weight);
    }
    if (c) {
      const Eigen::Matrix3Xd& acc = data.acc_;
      const Eigen::Matrix3Xd& alpha = data.alpha_;
      const Eigen::Vector3d rc = X.linear() * bd.com;
      const Eigen::Vector3d& w = data.w_WB_[b];
      const Eigen::Vector3d a_c = acc.col(b) + alpha.col(b).cross(rc) + w.cross(w.cross(rc));
      const Eigen::Vector3d F = bd.mass * a_c;
      const Eigen::Vector3d T = I_W * alpha.col(b) + w.cross(I_W * w);
      for (int a = 0; a < nd; ++a) {
        const int k = dofs[a];
        if (dofs_[k].type == JointType::kRevolute)
          (*c)[k] += jv[a].dot(F) + data.axis_W_[k].dot(T);
        else
          (*c)[k] += jv[a].dot(F);
      }
    }
  }
}

void RobotModel::CalcMassMatrix(const ModelData& data, Eigen::MatrixXd* M) const {
  CalcDynamicsTerms(data, M, nullptr, nullptr);
}

void RobotModel::CalcGravityCompensation(const ModelData& data, Eigen::VectorXd* g) const {
  CalcDynamicsTerms(data, nullptr, g, nullptr);
}

void RobotModel::CalcBiasForces(const ModelData& data, Eigen::VectorXd* c) const {
  CalcDynamicsTerms(data, nullptr, nullptr, c);
}

}  // namespace apverify::model
