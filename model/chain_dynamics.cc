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

using Lanes = ChainDynamics::Lanes;

// The helpers below take and return Lanes by value; they are internal and
// inlined, so GCC's note that such a return differs between the SSE2 and
// the AVX calling conventions concerns no call.
#pragma GCC diagnostic ignored "-Wpsabi"
#define APV_INLINE inline __attribute__((always_inline))
APV_INLINE Lanes ToLanes(const Vec3& a) { return Lanes{a.x(), a.y(), a.z(), 0}; }
void ToColumns(const Mat3& A, Lanes* cols) {
  for (int c = 0; c < 3; ++c) cols[c] = ToLanes(A.col(c));
}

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
    : a0_(ToLanes(-gravity)), num_dofs_(num_dofs) {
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
      e.lambda = ToLanes(I.diagonal());
    } else {
      const Eigen::SelfAdjointEigenSolver<Mat3> es(0.5 * (I + I.transpose()));
      Q[i] = es.eigenvectors();
      if (Q[i].determinant() < 0) Q[i].col(2) *= -1;
      e.lambda = ToLanes(es.eigenvalues());
    }
    e.com = ToLanes(Q[i].transpose() * mp.com);
  }
  for (int i = 0; i < ne; ++i) {
    Entry& e = entries_[i];
    const Mat3 QPt = e.parent >= 0 ? Mat3(Q[e.parent].transpose()) : Mat3::Identity();
    const Mat3 A = QPt * X_joint[i].linear();
    const Mat3 K = Skew(axis[i]);
    ToColumns(A * Q[i], e.A0);
    ToColumns(A * K * Q[i], e.A1);
    ToColumns(A * K * K * Q[i], e.A2);
    e.t = ToLanes(QPt * X_joint[i].translation());
    e.axis = ToLanes(A * axis[i]);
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

// The pass's arithmetic on 3-vectors in Lanes (lane 3 never read) and 3x3
// matrices as three such columns. Each lane computes what the scalar
// formula computes for its coordinate, in the same order (x = a1 b2 - a2 b1,
// sums left to right), so the results do not depend on the lane width.
APV_INLINE Lanes Yzx(Lanes a) { return __builtin_shufflevector(a, a, 1, 2, 0, 3); }
APV_INLINE Lanes Splat(double x) { return Lanes{x, x, x, x}; }
// a x b: t = a b_yzx - a_yzx b holds (z, x, y), each as the scalar formula
// (t_0 = a0 b1 - a1 b0), and t_yzx is the cross product.
APV_INLINE Lanes Cross(Lanes a, Lanes b) { return Yzx(a * Yzx(b) - Yzx(a) * b); }
APV_INLINE double Dot(Lanes a, Lanes b) {
  const Lanes p = a * b;
  return p[0] + p[1] + p[2];
}
// A b, A by its columns: (A_0 b0 + A_1 b1) + A_2 b2.
APV_INLINE Lanes MatVec(const Lanes* A, Lanes b) {
  return A[0] * Splat(b[0]) + A[1] * Splat(b[1]) + A[2] * Splat(b[2]);
}
// The momentum of inertia (m, h, J) moving with [w; v]: [J w + h x v; m v - h x w].
APV_INLINE void MomentumOf(double m, Lanes h, const Lanes* J, Lanes w, Lanes v, Lanes* n,
                           Lanes* p) {
  *n = MatVec(J, w) + Cross(h, v);
  *p = Splat(m) * v - Cross(h, w);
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

void ChainDynamics::SetReference(const double* q_ref, const double* sin_ref,
                                 const double* cos_ref, Workspace* ws) const {
  const int ne = static_cast<int>(entries_.size());
  for (int i = 0; i < ne; ++i) {
    const int k = entries_[i].dof;
    ws->ref_q[i] = q_ref[k];
    if (entries_[i].revolute) {
      ws->ref_sin[i] = sin_ref[k];
      ws->ref_cos[i] = cos_ref[k];
    }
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
    const Lanes vqd = Splat(qd);
    // The joint's rotation: A0 + sin q A1 + (1 - cos q) A2, or A0.
    Lanes A[3];
    if (e.revolute) {
      double s, c;
      const double d = ws->has_reference ? qk - ws->ref_q[i] : kReferenceReach + 1;
      if (std::abs(d) <= kReferenceReach)  // false for a NaN angle
        SinCosNear(d, ws->ref_sin[i], ws->ref_cos[i], &s, &c);
      else
        ::sincos(qk, &s, &c);
      const Lanes vs = Splat(s), omc = Splat(1 - c);
      for (int k = 0; k < 3; ++k) A[k] = e.A0[k] + vs * e.A1[k] + omc * e.A2[k];
    } else {
      for (int k = 0; k < 3; ++k) A[k] = e.A0[k];
    }
    Lanes a, w, v, aw, av;
    if (e.parent < 0) {
      for (int k = 0; k < 3; ++k) x.R[k] = A[k];
      x.p = e.t;
      a = e.axis;
      w = v = aw = Lanes{0, 0, 0, 0};
      av = a0_;
    } else {
      const Node& P = nodes[e.parent];
      for (int k = 0; k < 3; ++k) x.R[k] = MatVec(P.R, A[k]);
      x.p = P.p + MatVec(P.R, e.t);
      a = MatVec(P.R, e.axis);
      w = P.w;
      v = P.v;
      aw = P.aw;
      av = P.av;
    }
    if (e.revolute) {
      x.sw = a;
      x.sv = Cross(x.p, a);
      w += vqd * x.sw;
      v += vqd * x.sv;
      aw += vqd * Cross(w, x.sw);
      av += vqd * (Cross(w, x.sv) + Cross(v, x.sw));
    } else {
      x.p += Splat(qk) * a;
      x.sw = Lanes{0, 0, 0, 0};
      x.sv = a;
      v += vqd * x.sv;
      av += vqd * Cross(w, x.sv);
    }
    x.w = w;
    x.v = v;
    x.aw = aw;
    x.av = av;
    const double m = e.m;
    const Lanes c = MatVec(x.R, e.com) + x.p;
    x.h = Splat(m) * c;
    x.m = m;
    // J = R diag(lambda) R^T + (h . c) 1 - h c^T, symmetric: the upper
    // triangle's entry (r, s), r <= s, is lane r of U_s = sum_k (R_k
    // lambda_k) R_sk - h c_s (+ h . c for r = s); the lower one mirrors it.
    const double hc = Dot(x.h, c);
    const Lanes* R = x.R;
    const Lanes RL[3] = {R[0] * Splat(e.lambda[0]), R[1] * Splat(e.lambda[1]),
                         R[2] * Splat(e.lambda[2])};
    Lanes U[3];
    for (int s = 0; s < 3; ++s)
      U[s] = RL[0] * Splat(R[0][s]) + RL[1] * Splat(R[1][s]) + RL[2] * Splat(R[2][s]) -
             x.h * Splat(c[s]);
    // By shuffles in registers: a column assembled by stores of its lanes
    // and then loaded whole would wait for the stores (no forwarding).
    const Lanes vhc = Splat(hc);
    // (__builtin_shufflevector(a, b, i...): lane i of a, or i - 4 of b.)
    U[0] = __builtin_shufflevector(U[0], U[0] + vhc, 4, 1, 2, 3);
    U[1] = __builtin_shufflevector(U[1], U[1] + vhc, 0, 5, 2, 3);
    U[2] = __builtin_shufflevector(U[2], U[2] + vhc, 0, 1, 6, 3);
    Lanes J[3];
    J[0] = __builtin_shufflevector(__builtin_shufflevector(U[0], U[1], 0, 4, 2, 3), U[2], 0, 1,
                                   4, 3);
    J[1] = __builtin_shufflevector(U[1], U[2], 0, 1, 5, 3);
    J[2] = U[2];
    for (int k = 0; k < 3; ++k) x.J[k] = J[k];
    Lanes na, pa, nv, pv;
    MomentumOf(m, x.h, J, aw, av, &na, &pa);
    MomentumOf(m, x.h, J, w, v, &nv, &pv);
    x.fn = na + Cross(w, nv) + Cross(v, pv);
    x.fp = pa + Cross(w, pv);
  }
  // Children first: the subtrees' inertias and forces, and M.
  double* M = ws->M.data();
  const int n = num_dofs_;
  for (int i = ne - 1; i >= 0; --i) {
    const Entry& e = entries_[i];
    Node& x = nodes[i];
    const int k = e.dof;
    Lanes Fn, Fp;  // I^C S
    if (e.revolute) {
      MomentumOf(x.m, x.h, x.J, x.sw, x.sv, &Fn, &Fp);
    } else {
      Fn = Cross(x.h, x.sv);
      Fp = Splat(x.m) * x.sv;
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
      P.h += x.h;
      P.fn += x.fn;
      P.fp += x.fp;
      for (int r = 0; r < 3; ++r) P.J[r] += x.J[r];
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
