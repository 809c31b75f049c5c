// RobotModel's forward dynamics for the fast plant: qddot = M^-1 (tau - c - g)
// by Featherstone's recursive algorithms, allocation free. The composite
// rigid bodies (CRBA) give M, the recursive Newton-Euler algorithm (RNEA, at
// qddot = 0, gravity as the base's acceleration) gives c + g, and M = L D L^T
// (model/small_ldlt.h) solves. For the few dofs of a robot arm this costs
// less than the articulated-body algorithm, which forms 6x6 articulated
// inertias (on the M545 with the kinematics, model_bench's BM_QddotByRecursive:
// 0.48 us; the articulated-body algorithm after SetState took 0.62 us).
//
// Every spatial quantity is in world coordinates about the world origin
// (angular part first), so no link-to-link transforms are needed.
//  * motion subspace of dof k: S = [a; o x a] (revolute, axis a through o),
//    S = [0; a] (prismatic);
//  * body velocity v = [w; v_O], v_O the velocity of the body point at the
//    world origin: v_Bo + p_Bo x w;
//  * a body's inertia as mass m, first moment h = m c and rotational inertia
//    about the origin J = I_c + m (|c|^2 1 - c c^T); applied to a motion
//    [w; v] it gives the momentum [J w + h x v; m v - h x w];
//  * RNEA: a = a_parent + v x S qdot_k (a_0 = [0; -g] for the fixed base),
//    f = I a + v x* (I v), forces summed children first, c_k + g_k = S^T f;
//  * CRBA: composite inertias summed children first; F = I^C_k S_k and
//    M_ik = S_i^T F for dof k and every dof i on its path to the base.
// The kinematics are its own (the joint rotation by Rodrigues from per-link
// constants), fused into the forward pass; SetState's are not touched.
// tests/model/forward_dynamics_test.cc holds it by hand and to
// M^-1 (tau - c - g) from CalcDynamicsTerms (the Jacobians' virtual work).
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "model/robot_model.h"
#include "model/small_ldlt.h"

namespace apverify::model {
namespace {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

// The momentum of inertia (m, h, J) moving with [w; v]: [J w + h x v; m v - h x w].
inline __attribute__((always_inline)) void Momentum(double m, const Vec3& h, const Mat3& J,
                                                    const Vec3& w, const Vec3& v, Vec3* n,
                                                    Vec3* p) {
  *n = J * w + h.cross(v);
  *p = m * v - h.cross(w);
}

}  // namespace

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
  qddot->resize(n);
  ModelData::Recursive& R = data->recursive_;
  // Parents first: each moving body's pose and velocity, inertia,
  // acceleration at qddot = 0 and the force that takes (RNEA's forward
  // pass); composites start as the body. The fixed base's poses are
  // SetState's constant ones, at rest.
  const Vec3 a0_v = -description_.gravity;
  for (int li : moving_links_) {
    const Link& l = links_[li];
    const int b = l.body;
    const bool at_base = base_body_[l.parent];
    const Mat3& R_P = at_base ? data->X_WB_[l.parent].linear() : R.R_WB[l.parent];
    const Vec3& p_P = at_base ? data->X_WB_[l.parent].translation() : R.p_WB[l.parent];
    const Vec3 zero = Vec3::Zero();
    const Vec3& w_P = at_base ? zero : R.w_WB[l.parent];
    const Vec3& v_P = at_base ? zero : R.v_WBo[l.parent];
    // X_WB = X_WP X_PJ X_JB(q): the joint turns about or slides along its axis.
    Mat3& R_B = R.R_WB[b];
    Vec3& p_B = R.p_WB[b];
    Vec3& w = R.w_WB[b];
    Vec3& v_Bo = R.v_WBo[b];
    p_B = p_P + R_P * l.X_PJ.translation();
    w = w_P;
    Vec3 a_W = Vec3::Zero();
    const bool revolute = l.dof >= 0 && l.type == JointType::kRevolute;
    const bool prismatic = l.dof >= 0 && !revolute;
    if (l.dof >= 0) a_W = R_P * l.axis_P;
    if (revolute) {
      const double s = std::sin(q[l.dof]), c = std::cos(q[l.dof]);
      const Mat3 A_R = l.X_PJ.linear() + s * l.A_K + (1 - c) * l.A_K2;
      R_B.noalias() = R_P * A_R;
      w += qdot[l.dof] * a_W;
    } else {
      R_B.noalias() = R_P * l.X_PJ.linear();
      if (prismatic) p_B += q[l.dof] * a_W;
    }
    v_Bo = v_P + w_P.cross(p_B - p_P);
    if (prismatic) v_Bo += qdot[l.dof] * a_W;
    const BodyDescription& bd = description_.bodies[b];
    const double m = bd.mass;
    const Vec3 c = R_B * bd.com + p_B;
    const Vec3 h = m * c;
    const Mat3 RI = R_B * bd.inertia_com;
    Mat3 J;
    J.noalias() = RI * R_B.transpose();
    J.noalias() -= h * c.transpose();
    J.diagonal().array() += h.dot(c);
    R.m[b] = m;
    R.h[b] = h;
    R.J[b] = J;
    const Vec3 v_O = v_Bo + p_B.cross(w);
    Vec3 a_w = at_base ? Vec3::Zero() : R.acc_w[l.parent];
    Vec3 a_v = at_base ? a0_v : R.acc_v[l.parent];
    if (l.dof >= 0) {
      const int k = l.dof;
      Vec3& s_w = R.s_w[k];
      Vec3& s_v = R.s_v[k];
      if (revolute) {
        s_w = a_W;
        s_v = p_B.cross(a_W);
      } else {
        s_w.setZero();
        s_v = a_W;
      }
      // + v x S qdot_k (motion cross product).
      const double qd = qdot[k];
      a_w += qd * w.cross(s_w);
      a_v += qd * (w.cross(s_v) + v_O.cross(s_w));
    }
    R.acc_w[b] = a_w;
    R.acc_v[b] = a_v;
    // f = I a + v x* (I v), v x* [n; p] = [w x n + v_O x p; w x p].
    Vec3 n_a, p_a, n_v, p_v;
    Momentum(m, h, J, a_w, a_v, &n_a, &p_a);
    Momentum(m, h, J, w, v_O, &n_v, &p_v);
    R.f_n[b] = n_a + w.cross(n_v) + v_O.cross(p_v);
    R.f_p[b] = p_a + w.cross(p_v);
  }
  // Children first: composite inertias and subtree forces, M and c + g.
  Eigen::MatrixXd& M = R.M;
  Eigen::VectorXd& rhs = R.rhs;
  for (auto it = moving_links_.rbegin(); it != moving_links_.rend(); ++it) {
    const Link& l = links_[*it];
    const int b = l.body;
    if (l.dof >= 0) {
      const int k = l.dof;
      const Vec3& s_w = R.s_w[k];
      const Vec3& s_v = R.s_v[k];
      Vec3 F_n, F_p;
      Momentum(R.m[b], R.h[b], R.J[b], s_w, s_v, &F_n, &F_p);
      for (int i : body_dofs_[b]) {
        const double M_ik = R.s_w[i].dot(F_n) + R.s_v[i].dot(F_p);
        M(i, k) = M_ik;
        M(k, i) = M_ik;
      }
      rhs[k] = tau[k] - (s_w.dot(R.f_n[b]) + s_v.dot(R.f_p[b]));
    }
    if (!base_body_[l.parent]) {
      const int p = l.parent;
      R.m[p] += R.m[b];
      R.h[p] += R.h[b];
      R.J[p] += R.J[b];
      R.f_n[p] += R.f_n[b];
      R.f_p[p] += R.f_p[b];
    }
  }
  // M qddot = tau - c - g. M is positive definite; a pivot that is not
  // (non-finite states) leaves qddot NaN for the integrator to reject.
  if (!R.ldlt.Compute(M)) {
    qddot->setConstant(std::numeric_limits<double>::quiet_NaN());
    return;
  }
  R.ldlt.Solve(rhs, qddot);
}

}  // namespace apverify::model
