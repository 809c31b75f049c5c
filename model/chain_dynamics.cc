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

#include <atomic>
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
  ws.ref_q.assign(entries_.size(), 0.0);
  ws.ref_sin.assign(entries_.size(), 0.0);
  ws.ref_cos.assign(entries_.size(), 1.0);
  ws.M.setZero(num_dofs_, num_dofs_);  // entries of dofs on different branches stay 0
  ws.rhs.setZero(num_dofs_);
  ws.ldlt.Resize(num_dofs_);
  return ws;
}

namespace {

// The pass's arithmetic on plain arrays of doubles (3x3 matrices column
// major, as Eigen stores them: A(r, c) = a[r + 3 c]), each sum taken left to
// right. Written out instead of Eigen's fixed-size expressions, which store
// a 3-vector as a pair and a single and load it back as other pairs: a load
// across two stores waits for both to retire (no store forwarding).
inline void Cross(const double* a, const double* b, double* out) {
  const double x = a[1] * b[2] - a[2] * b[1];
  const double y = a[2] * b[0] - a[0] * b[2];
  const double z = a[0] * b[1] - a[1] * b[0];
  out[0] = x;
  out[1] = y;
  out[2] = z;
}
inline double Dot(const double* a, const double* b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
// out = A b (A column major).
inline void MatVec(const double* A, const double* b, double* out) {
  const double x = A[0] * b[0] + A[3] * b[1] + A[6] * b[2];
  const double y = A[1] * b[0] + A[4] * b[1] + A[7] * b[2];
  const double z = A[2] * b[0] + A[5] * b[1] + A[8] * b[2];
  out[0] = x;
  out[1] = y;
  out[2] = z;
}
// The momentum of inertia (m, h, J) moving with [w; v]: [J w + h x v; m v - h x w].
inline void MomentumOf(double m, const double* h, const double* J, const double* w, const double* v,
                       double* n, double* p) {
  double Jw[3], hv[3], hw[3];
  MatVec(J, w, Jw);
  Cross(h, v, hv);
  Cross(h, w, hw);
  for (int r = 0; r < 3; ++r) {
    n[r] = Jw[r] + hv[r];
    p[r] = m * v[r] - hw[r];
  }
}

}  // namespace

void ChainDynamics::SinCosNear(double d, double s0, double c0, double* s, double* c) {
  // The Taylor polynomials of d through d^9 and d^8: the next terms are below
  // 1e-19 relative for |d| <= kReferenceReach.
  const double d2 = d * d;
  const double sd =
      d + d * d2 * (-1.0 / 6 + d2 * (1.0 / 120 + d2 * (-1.0 / 5040 + d2 * (1.0 / 362880))));
  const double cd = 1 + d2 * (-0.5 + d2 * (1.0 / 24 + d2 * (-1.0 / 720 + d2 * (1.0 / 40320))));
  *s = s0 * cd + c0 * sd;
  *c = c0 * cd - s0 * sd;
}

void ChainDynamics::SetReference(const double* q_ref, Workspace* ws) const {
  const int ne = static_cast<int>(entries_.size());
  for (int i = 0; i < ne; ++i) {
    const double q0 = q_ref[entries_[i].dof];
    ws->ref_q[i] = q0;
    if (entries_[i].revolute) ::sincos(q0, &ws->ref_sin[i], &ws->ref_cos[i]);
  }
  ws->has_reference = true;
}

std::atomic<bool> ChainDynamics::allow_avx2_{true};

void ChainDynamics::AllowAvx2(bool on) { allow_avx2_.store(on, std::memory_order_relaxed); }

bool ChainDynamics::UsesAvx2() {
#if defined(__x86_64__) && defined(__GNUC__)
  static const bool cpu_has = __builtin_cpu_supports("avx2");
  return cpu_has && allow_avx2_.load(std::memory_order_relaxed);
#else
  return false;
#endif
}

inline __attribute__((always_inline)) void ChainDynamics::Pass(const double* q,
                                                               const double* qdot,
                                                               Workspace* ws) const {
  // Parents first: pose, velocity, acceleration at qddot = 0, inertia and
  // the force that takes.
  Node* nodes = ws->nodes.data();
  const int ne = static_cast<int>(entries_.size());
  for (int i = 0; i < ne; ++i) {
    const Entry& e = entries_[i];
    Node& x = nodes[i];
    const double qk = q[e.dof], qd = qdot[e.dof];
    // The joint's rotation: A0 + sin q A1 + (1 - cos q) A2, or A0.
    double A[9];
    const double* A0 = e.A0.data();
    if (e.revolute) {
      double s, c;
      const double d = ws->has_reference ? qk - ws->ref_q[i] : kReferenceReach + 1;
      if (std::abs(d) <= kReferenceReach)  // false for a NaN angle
        SinCosNear(d, ws->ref_sin[i], ws->ref_cos[i], &s, &c);
      else
        ::sincos(qk, &s, &c);
      const double omc = 1 - c;
      const double *A1 = e.A1.data(), *A2 = e.A2.data();
      for (int k = 0; k < 9; ++k) A[k] = A0[k] + s * A1[k] + omc * A2[k];
    } else {
      for (int k = 0; k < 9; ++k) A[k] = A0[k];
    }
    double a[3];
    if (e.parent < 0) {
      for (int k = 0; k < 9; ++k) x.R[k] = A[k];
      for (int r = 0; r < 3; ++r) {
        x.p[r] = e.t[r];
        a[r] = e.axis[r];
        x.w[r] = 0;
        x.v[r] = 0;
        x.aw[r] = 0;
        x.av[r] = a0_[r];
      }
    } else {
      const Node& P = nodes[e.parent];
      for (int col = 0; col < 3; ++col) MatVec(P.R, A + 3 * col, x.R + 3 * col);
      double Rt[3];
      MatVec(P.R, e.t.data(), Rt);
      MatVec(P.R, e.axis.data(), a);
      for (int r = 0; r < 3; ++r) {
        x.p[r] = P.p[r] + Rt[r];
        x.w[r] = P.w[r];
        x.v[r] = P.v[r];
        x.aw[r] = P.aw[r];
        x.av[r] = P.av[r];
      }
    }
    if (e.revolute) {
      for (int r = 0; r < 3; ++r) x.sw[r] = a[r];
      Cross(x.p, a, x.sv);
      for (int r = 0; r < 3; ++r) {
        x.w[r] += qd * x.sw[r];
        x.v[r] += qd * x.sv[r];
      }
      double t1[3], t2[3], t3[3];
      Cross(x.w, x.sw, t1);
      Cross(x.w, x.sv, t2);
      Cross(x.v, x.sw, t3);
      for (int r = 0; r < 3; ++r) {
        x.aw[r] += qd * t1[r];
        x.av[r] += qd * (t2[r] + t3[r]);
      }
    } else {
      for (int r = 0; r < 3; ++r) {
        x.p[r] += qk * a[r];
        x.sw[r] = 0;
        x.sv[r] = a[r];
        x.v[r] += qd * x.sv[r];
      }
      double t2[3];
      Cross(x.w, x.sv, t2);
      for (int r = 0; r < 3; ++r) x.av[r] += qd * t2[r];
    }
    const double m = e.m;
    double c[3];
    MatVec(x.R, e.com.data(), c);
    for (int r = 0; r < 3; ++r) {
      c[r] += x.p[r];
      x.h[r] = m * c[r];
    }
    x.m = m;
    // J = R diag(lambda) R^T + (h . c) 1 - h c^T, the six entries of a
    // symmetric matrix.
    const double* R = x.R;
    const double* lambda = e.lambda.data();
    const double hc = Dot(x.h, c);
    for (int r = 0; r < 3; ++r)
      for (int s = r; s < 3; ++s) {
        double J = R[r] * lambda[0] * R[s] + R[r + 3] * lambda[1] * R[s + 3] +
                   R[r + 6] * lambda[2] * R[s + 6] - x.h[r] * c[s];
        if (r == s) J += hc;
        x.J[r + 3 * s] = J;
        x.J[s + 3 * r] = J;
      }
    double na[3], pa[3], nv[3], pv[3], wn[3], vp[3], wp[3];
    MomentumOf(m, x.h, x.J, x.aw, x.av, na, pa);
    MomentumOf(m, x.h, x.J, x.w, x.v, nv, pv);
    Cross(x.w, nv, wn);
    Cross(x.v, pv, vp);
    Cross(x.w, pv, wp);
    for (int r = 0; r < 3; ++r) {
      x.fn[r] = na[r] + wn[r] + vp[r];
      x.fp[r] = pa[r] + wp[r];
    }
  }
  // Children first: the subtrees' inertias and forces, and M.
  double* M = ws->M.data();
  const int n = num_dofs_;
  for (int i = ne - 1; i >= 0; --i) {
    const Entry& e = entries_[i];
    Node& x = nodes[i];
    const int k = e.dof;
    double Fn[3], Fp[3];  // I^C S
    if (e.revolute) {
      MomentumOf(x.m, x.h, x.J, x.sw, x.sv, Fn, Fp);
    } else {
      Cross(x.h, x.sv, Fn);
      for (int r = 0; r < 3; ++r) Fp[r] = x.m * x.sv[r];
    }
    for (int at = e.anc_begin; at < e.anc_end; ++at) {
      const int j = anc_[at];
      const double M_jk = Dot(nodes[j].sw, Fn) + Dot(nodes[j].sv, Fp);
      const int dj = entries_[j].dof;
      M[dj + n * k] = M_jk;
      M[k + n * dj] = M_jk;
    }
    if (e.parent >= 0) {
      Node& P = nodes[e.parent];
      P.m += x.m;
      for (int r = 0; r < 3; ++r) {
        P.h[r] += x.h[r];
        P.fn[r] += x.fn[r];
        P.fp[r] += x.fp[r];
      }
      for (int r = 0; r < 9; ++r) P.J[r] += x.J[r];
    }
  }
}

inline __attribute__((always_inline)) void ChainDynamics::ForwardDynamicsBody(
    const double* q, const double* qdot, const double* tau, Workspace* ws,
    Eigen::VectorXd* qddot) const {
  Pass(q, qdot, ws);
  // M qddot = tau - S^T f: a subtree's force is final once its children
  // are summed, which Pass has done for every node.
  for (size_t i = 0; i < entries_.size(); ++i) {
    const Node& x = ws->nodes[i];
    const int k = entries_[i].dof;
    ws->rhs[k] = tau[k] - (Dot(x.sw, x.fn) + Dot(x.sv, x.fp));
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

void ChainDynamics::ForwardDynamics(const double* q, const double* qdot, const double* tau,
                                    Workspace* ws, Eigen::VectorXd* qddot) const {
#if defined(__x86_64__) && defined(__GNUC__)
  if (UsesAvx2()) return ForwardDynamicsAvx2(q, qdot, tau, ws, qddot);
#endif
  ForwardDynamicsBody(q, qdot, tau, ws, qddot);
}

#if defined(__x86_64__) && defined(__GNUC__)
// The same source compiled for AVX2 (three-operand instructions: fewer
// register copies; no fused multiply-adds, which would round differently).
__attribute__((target("avx2"))) void ChainDynamics::ForwardDynamicsAvx2(
    const double* q, const double* qdot, const double* tau, Workspace* ws,
    Eigen::VectorXd* qddot) const {
  ForwardDynamicsBody(q, qdot, tau, ws, qddot);
}
#endif

}  // namespace apverify::model
