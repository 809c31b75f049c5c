// The recursive algorithms on the dofs' bodies (model/chain_dynamics.h):
// Newton-Euler (RNEA) at qddot = 0 for c + g, the composite rigid bodies
// (CRBA) for M, and M = L D L^T (model/small_ldlt.h) for qddot. For the few dofs
// of a robot arm this costs less than the articulated-body algorithm, which
// forms 6x6 articulated inertias.
//
// Every spatial quantity is in world coordinates about the world origin
// (angular part first), so no body-to-body transforms are needed:
//  * motion subspace of a dof: S = [a; p x a] (revolute, axis a through the
//    body origin p), S = [0; a] (prismatic);
//  * spatial velocity v = [w; v_O], v_O the velocity of the body point at the
//    world origin; a child's is its parent's plus S qdot;
//  * spatial acceleration at qddot = 0: a = a_parent + v x S qdot, from the
//    base's a_0 = [0; -g] (gravity as the base's acceleration);
//  * a body's inertia as mass m, first moment h = m c and rotational inertia
//    about the origin J = R diag(lambda) R^T + m (|c|^2 1 - c c^T), R the
//    body's principal axes; applied to a motion [w; v] it gives the momentum
//    [J w + h x v; m v - h x w];
//  * RNEA: f = I a + v x* (I v), v x* [n; p] = [w x n + v_O x p; w x p],
//    summed children first; c_k + g_k = S_k^T f;
//  * CRBA: the subtree's inertia I^C summed children first; F = I^C_k S_k and
//    M_jk = S_j^T F for every dof j from k to the base.
#include "model/chain_dynamics.h"

#include <cmath>
#include <limits>

#include <Eigen/Eigenvalues>

namespace apverify::model {
namespace {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

Mat3 Skew(const Vec3& a) {
  Mat3 K;
  K << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
  return K;
}

// The momentum of inertia (m, h, J) moving with [w; v]: [J w + h x v; m v - h x w].
inline __attribute__((always_inline)) void Momentum(double m, const Vec3& h, const Mat3& J,
                                                    const Vec3& w, const Vec3& v, Vec3* n,
                                                    Vec3* p) {
  *n = J * w + h.cross(v);
  *p = m * v - h.cross(w);
}

// Mass, centre of mass and inertia about it of bodies given in one frame.
struct MassProperties {
  double m{0};
  Vec3 com{Vec3::Zero()};
  Mat3 inertia{Mat3::Zero()};
};

MassProperties Combine(const std::vector<BodyDescription>& bodies, const std::vector<int>& members,
                       const std::vector<Eigen::Isometry3d>& X) {
  MassProperties mp;
  if (members.size() == 1) {  // the dof's own body, in its own frame
    const BodyDescription& b = bodies[members[0]];
    return {b.mass, b.com, b.inertia_com};
  }
  Vec3 first = Vec3::Zero();
  for (int b : members) {
    mp.m += bodies[b].mass;
    first += bodies[b].mass * (X[b] * bodies[b].com);
  }
  if (mp.m > 0) mp.com = first / mp.m;
  for (int b : members) {
    const BodyDescription& bd = bodies[b];
    const Mat3& R = X[b].linear();
    const Vec3 d = X[b] * bd.com - mp.com;
    mp.inertia += R * bd.inertia_com * R.transpose() +
                  bd.mass * (d.squaredNorm() * Mat3::Identity() - d * d.transpose());
  }
  return mp;
}

}  // namespace

ChainDynamics::ChainDynamics(const std::vector<Joint>& joints,
                             const std::vector<BodyDescription>& bodies,
                             const std::vector<bool>& base_body, const Eigen::Vector3d& gravity,
                             int num_dofs)
    : a0_(-gravity), num_dofs_(num_dofs) {
  const int nb = static_cast<int>(bodies.size());
  // X[b]: a base body's world pose, a moving body's pose in the (original)
  // frame of the dof body it is welded to (the identity for that body).
  std::vector<Eigen::Isometry3d> X(nb, Eigen::Isometry3d::Identity());
  std::vector<int> entry_of(nb, -1);
  std::vector<std::vector<int>> members;
  std::vector<Eigen::Isometry3d> X_joint;  // the joint frame in the parent entry's (or the world)
  std::vector<Vec3> axis;
  for (const Joint& j : joints) {
    if (j.parent < 0) continue;  // the root
    const int b = j.body, P = j.parent;
    if (base_body[b]) {
      X[b] = X[P] * j.X_PJ;
      continue;
    }
    if (j.dof < 0) {  // welded to a moving body: merged into its entry
      entry_of[b] = entry_of[P];
      X[b] = X[P] * j.X_PJ;
      members[entry_of[b]].push_back(b);
      continue;
    }
    Entry e;
    e.parent = base_body[P] ? -1 : entry_of[P];
    e.dof = j.dof;
    e.revolute = j.type == JointType::kRevolute;
    entry_of[b] = static_cast<int>(entries_.size());
    entries_.push_back(e);
    members.push_back({b});
    X_joint.push_back(X[P] * j.X_PJ);
    axis.push_back(j.axis);
  }
  // Principal axes: the body frame turned by Q, I_c = Q diag(lambda) Q^T (Q
  // the identity where I_c is diagonal already, as for the boxes of the M545).
  const int ne = static_cast<int>(entries_.size());
  std::vector<Mat3> Q(ne, Mat3::Identity());
  for (int i = 0; i < ne; ++i) {
    const MassProperties mp = Combine(bodies, members[i], X);
    Entry& e = entries_[i];
    e.m = mp.m;
    const Mat3& I = mp.inertia;
    if (I(0, 1) == 0 && I(0, 2) == 0 && I(1, 2) == 0 && I(1, 0) == 0 && I(2, 0) == 0 &&
        I(2, 1) == 0) {
      e.lambda = I.diagonal();
    } else {
      const Eigen::SelfAdjointEigenSolver<Mat3> es(0.5 * (I + I.transpose()));
      Q[i] = es.eigenvectors();
      if (Q[i].determinant() < 0) Q[i].col(2) *= -1;
      e.lambda = es.eigenvalues();
    }
    e.com = Q[i].transpose() * mp.com;
  }
  for (int i = 0; i < ne; ++i) {
    Entry& e = entries_[i];
    const Mat3 QPt = e.parent >= 0 ? Mat3(Q[e.parent].transpose()) : Mat3::Identity();
    const Mat3 A = QPt * X_joint[i].linear();
    const Mat3 K = Skew(axis[i]);
    e.A0 = A * Q[i];
    e.A1 = A * K * Q[i];
    e.A2 = A * K * K * Q[i];
    e.t = QPt * X_joint[i].translation();
    e.axis = A * axis[i];
    e.anc_begin = static_cast<int>(anc_.size());
    for (int at = i; at >= 0; at = entries_[at].parent) anc_.push_back(at);
    e.anc_end = static_cast<int>(anc_.size());
  }
}

ChainDynamics::Workspace ChainDynamics::MakeWorkspace() const {
  Workspace ws;
  ws.nodes.assign(entries_.size(), Node{});
  ws.M.setZero(num_dofs_, num_dofs_);  // entries of dofs on different branches stay 0
  ws.rhs.setZero(num_dofs_);
  ws.ldlt.Resize(num_dofs_);
  return ws;
}

void ChainDynamics::Pass(const double* q, const double* qdot, Workspace* ws) const {
  // Parents first: pose, velocity, acceleration at qddot = 0, inertia and
  // the force that takes.
  Node* nodes = ws->nodes.data();
  const int ne = static_cast<int>(entries_.size());
  for (int i = 0; i < ne; ++i) {
    const Entry& e = entries_[i];
    Node& x = nodes[i];
    const double qk = q[e.dof], qd = qdot[e.dof];
    // The joint's rotation: A0 + sin q A1 + (1 - cos q) A2, or A0.
    Mat3 A;
    if (e.revolute) {
      double s, c;
      ::sincos(qk, &s, &c);
      A = e.A0 + s * e.A1 + (1 - c) * e.A2;
    } else {
      A = e.A0;
    }
    Vec3 a;
    if (e.parent < 0) {
      x.R = A;
      x.p = e.t;
      a = e.axis;
      x.w.setZero();
      x.v.setZero();
      x.aw.setZero();
      x.av = a0_;
    } else {
      const Node& P = nodes[e.parent];
      x.R.noalias() = P.R * A;
      x.p.noalias() = P.p + P.R * e.t;
      a.noalias() = P.R * e.axis;
      x.w = P.w;
      x.v = P.v;
      x.aw = P.aw;
      x.av = P.av;
    }
    if (e.revolute) {
      x.sw = a;
      x.sv = x.p.cross(a);
      x.w += qd * x.sw;
      x.v += qd * x.sv;
      x.aw += qd * x.w.cross(x.sw);
      x.av += qd * (x.w.cross(x.sv) + x.v.cross(x.sw));
    } else {
      x.p += qk * a;
      x.sw.setZero();
      x.sv = a;
      x.v += qd * x.sv;
      x.av += qd * x.w.cross(x.sv);
    }
    const double m = e.m;
    const Vec3 c = x.p + x.R * e.com;
    x.m = m;
    x.h = m * c;
    // J = R diag(lambda) R^T + (h . c) 1 - h c^T, the six entries of a
    // symmetric matrix.
    const Mat3 U = x.R * e.lambda.asDiagonal();
    const double hc = x.h.dot(c);
    for (int r = 0; r < 3; ++r)
      for (int s = r; s < 3; ++s) {
        double J = U(r, 0) * x.R(s, 0) + U(r, 1) * x.R(s, 1) + U(r, 2) * x.R(s, 2) - x.h[r] * c[s];
        if (r == s) J += hc;
        x.J(r, s) = J;
        x.J(s, r) = J;
      }
    Vec3 na, pa, nv, pv;
    Momentum(m, x.h, x.J, x.aw, x.av, &na, &pa);
    Momentum(m, x.h, x.J, x.w, x.v, &nv, &pv);
    x.fn = na + x.w.cross(nv) + x.v.cross(pv);
    x.fp = pa + x.w.cross(pv);
  }
  // Children first: the subtrees' inertias and forces, and M.
  Eigen::MatrixXd& M = ws->M;
  for (int i = ne - 1; i >= 0; --i) {
    const Entry& e = entries_[i];
    Node& x = nodes[i];
    const int k = e.dof;
    Vec3 Fn, Fp;  // I^C S
    if (e.revolute) {
      Momentum(x.m, x.h, x.J, x.sw, x.sv, &Fn, &Fp);
    } else {
      Fn = x.h.cross(x.sv);
      Fp = x.m * x.sv;
    }
    for (int at = e.anc_begin; at < e.anc_end; ++at) {
      const int j = anc_[at];
      const double M_jk = nodes[j].sw.dot(Fn) + nodes[j].sv.dot(Fp);
      const int dj = entries_[j].dof;
      M(dj, k) = M_jk;
      M(k, dj) = M_jk;
    }
    if (e.parent >= 0) {
      Node& P = nodes[e.parent];
      P.m += x.m;
      P.h += x.h;
      P.J += x.J;
      P.fn += x.fn;
      P.fp += x.fp;
    }
  }
}

void ChainDynamics::ForwardDynamics(const double* q, const double* qdot, const double* tau,
                                    Workspace* ws, Eigen::VectorXd* qddot) const {
  Pass(q, qdot, ws);
  // M qddot = tau - S^T f: a subtree's force is final once its children
  // are summed, which Pass has done for every node.
  for (size_t i = 0; i < entries_.size(); ++i) {
    const Node& x = ws->nodes[i];
    const int k = entries_[i].dof;
    ws->rhs[k] = tau[k] - (x.sw.dot(x.fn) + x.sv.dot(x.fp));
  }
  if (qddot->size() != num_dofs_) qddot->resize(num_dofs_);
  // A pivot that is not positive (non-finite states) leaves qddot NaN for
  // the integrator to reject.
  if (!ws->ldlt.Compute(ws->M)) {
    qddot->setConstant(std::numeric_limits<double>::quiet_NaN());
    return;
  }
  ws->ldlt.Solve(ws->rhs, qddot);
}

}  // namespace apverify::model
