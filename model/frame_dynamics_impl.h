#pragma once
// The templates of model/frame_dynamics.h, for the translation units that
// instantiate them: model/frame_dynamics.cc (double, Interval) and
// analysis/bounds/affine_dynamics.cc (affine forms). Each must be compiled
// with -frounding-math. A scalar S needs S(double), +, -, *, and a
// Square(S) found by ordinary or argument-dependent lookup.
#include <cmath>
#include <vector>

#include "model/frame_dynamics.h"
#include "model/interval.h"

namespace apverify::model {

inline double Square(double x) { return x * x; }

namespace frame_detail {

template <class S>
Vec3<S> FromEigen(const Eigen::Vector3d& d) {
  return {S(d[0]), S(d[1]), S(d[2])};
}
template <class S>
Vec3<S> Add(const Vec3<S>& a, const Vec3<S>& b) {
  return {a[0] + b[0], a[1] + b[1], a[2] + b[2]};
}
template <class S>
Vec3<S> Sub(const Vec3<S>& a, const Vec3<S>& b) {
  return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}
template <class S>
Vec3<S> Scale(const S& k, const Vec3<S>& v) {
  return {k * v[0], k * v[1], k * v[2]};
}
template <class S>
S Dot(const Vec3<S>& a, const Vec3<S>& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
// |v|^2, as squares (tighter than v . v for intervals around 0).
template <class S>
S SquaredNorm(const Vec3<S>& v) {
  return Square(v[0]) + Square(v[1]) + Square(v[2]);
}
template <class S>
Vec3<S> Cross(const Vec3<S>& a, const Vec3<S>& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
// R v and R^T v for a constant R.
template <class S>
Vec3<S> Mul(const Eigen::Matrix3d& R, const Vec3<S>& v) {
  Vec3<S> out;
  for (int i = 0; i < 3; ++i) out[i] = R(i, 0) * v[0] + R(i, 1) * v[1] + R(i, 2) * v[2];
  return out;
}
template <class S>
Vec3<S> MulT(const Eigen::Matrix3d& R, const Vec3<S>& v) {
  Vec3<S> out;
  for (int i = 0; i < 3; ++i) out[i] = R(0, i) * v[0] + R(1, i) * v[1] + R(2, i) * v[2];
  return out;
}
// v in the joint frame, in the child's frame rotated by the angle (s, c)
// about the axis a: R^T v = c v + (1 - c) (a . v) a - s a x v, written as
// (a . v) a + c (v - (a . v) a) - s a x v, the same map for any a: a vector
// along the axis then comes out exact whatever the interval of the angle.
template <class S>
Vec3<S> RotateBack(const Vec3<S>& a, const S& s, const S& c, const Vec3<S>& v) {
  const Vec3<S> along = Scale(Dot(a, v), a);
  return Sub(Add(along, Scale(c, Sub(v, along))), Scale(s, Cross(a, v)));
}
template <class S>
Vec3<S> Zero() {
  return {S(0), S(0), S(0)};
}

}  // namespace frame_detail

using namespace frame_detail;

template <class S>
void FrameDynamics::CalcFrames(const Joints<S>& joints, Frames<S>* f) const {
  const size_t nb = bodies_.size();
  f->axis.resize(nb);
  f->origin.resize(nb);
  f->gravity.resize(nb);
  for (size_t bi = 0; bi < nb; ++bi) {
    const Body& b = bodies_[bi];
    std::vector<Vec3<S>>& axis = f->axis[bi];
    std::vector<Vec3<S>>& origin = f->origin[bi];
    axis.clear();
    origin.clear();
    Vec3<S> gravity = FromEigen<S>(gravity_);
    if (b.parent >= 0) {
      axis = f->axis[b.parent];
      origin = f->origin[b.parent];
      gravity = f->gravity[b.parent];
    }
    const Vec3<S> p_PJ = FromEigen<S>(b.p_PJ);
    const Vec3<S> a = FromEigen<S>(b.axis);
    // Parent frame -> joint frame -> child frame.
    const auto direction = [&](const Vec3<S>& v_P) {
      const Vec3<S> v_J = MulT(b.R_PJ, v_P);
      if (b.dof >= 0 && b.revolute) return RotateBack(a, joints.sin[b.dof], joints.cos[b.dof], v_J);
      return v_J;
    };
    const auto point = [&](const Vec3<S>& p_P) {
      const Vec3<S> p_J = MulT(b.R_PJ, Sub(p_P, p_PJ));
      if (b.dof < 0) return p_J;
      if (b.revolute) return RotateBack(a, joints.sin[b.dof], joints.cos[b.dof], p_J);
      return Sub(p_J, Scale(joints.q[b.dof], a));
    };
    for (size_t k = 0; k < axis.size(); ++k) {
      axis[k] = direction(axis[k]);
      origin[k] = point(origin[k]);
    }
    gravity = direction(gravity);
    if (b.dof >= 0) {
      // The joint's own axis is fixed in its child's frame; the child's
      // origin lies on it (a revolute joint's origin; any point for a
      // prismatic one).
      axis.push_back(a);
      origin.push_back(Zero<S>());
    }
    f->gravity[bi] = gravity;
  }
}

template <class S>
void FrameDynamics::CalcPointJacobian(const Frames<S>& f, int b, const Vec3<S>& p,
                                      std::vector<Vec3<S>>* J) const {
  const std::vector<int>& chain = bodies_[b].chain;
  J->resize(chain.size());
  for (size_t c = 0; c < chain.size(); ++c)
    (*J)[c] = IsRevolute(chain[c]) ? Cross(f.axis[b][c], Sub(p, f.origin[b][c])) : f.axis[b][c];
}

template <class S>
void FrameDynamics::CalcRotationJacobian(const Frames<S>& f, int b,
                                         std::vector<Vec3<S>>* Jw) const {
  const std::vector<int>& chain = bodies_[b].chain;
  Jw->resize(chain.size());
  for (size_t c = 0; c < chain.size(); ++c)
    (*Jw)[c] = IsRevolute(chain[c]) ? f.axis[b][c] : Zero<S>();
}

template <class S>
void FrameDynamics::CalcJacobianHessian(const Frames<S>& f, int b, const std::vector<Vec3<S>>& J,
                                        std::vector<Vec3<S>>* H) const {
  const std::vector<int>& chain = bodies_[b].chain;
  const size_t m = chain.size();
  H->resize(m * m);
  for (size_t c = 0; c < m; ++c)
    for (size_t e = 0; e < m; ++e) {
      // Above c on the chain, dof e turns axis, origin and point together; at
      // or below it, only the point moves, by its column J_e.
      Vec3<S>& h = (*H)[c * m + e];
      if (e < c)
        h = IsRevolute(chain[e]) ? Cross(f.axis[b][e], J[c]) : Zero<S>();
      else
        h = IsRevolute(chain[c]) ? Cross(f.axis[b][c], J[e]) : Zero<S>();
    }
}

template <class S>
void FrameDynamics::CalcRotationHessian(const Frames<S>& f, int b,
                                        std::vector<Vec3<S>>* Hw) const {
  const std::vector<int>& chain = bodies_[b].chain;
  const size_t m = chain.size();
  Hw->resize(m * m);
  for (size_t c = 0; c < m; ++c)
    for (size_t e = 0; e < m; ++e)
      (*Hw)[c * m + e] = e < c && IsRevolute(chain[e]) && IsRevolute(chain[c])
                             ? Cross(f.axis[b][e], f.axis[b][c])
                             : Zero<S>();
}

template <class S>
void FrameDynamics::CalcTerms(const Frames<S>& f, std::vector<NotDeduced<S>>* M,
                              std::vector<NotDeduced<S>>* g, std::vector<NotDeduced<S>>* dg,
                              std::vector<NotDeduced<S>>* gamma,
                              std::vector<NotDeduced<S>>* dM) const {
  const int n = num_dofs_;
  if (M) M->assign(n * n, S(0));
  if (g) g->assign(n, S(0));
  if (dg) dg->assign(n * n, S(0));
  if (gamma) gamma->assign(n * n * n, S(0));
  if (dM) dM->assign(n * n * n, S(0));
  std::vector<Vec3<S>> Jc, Jw, Hc, Hw;
  for (size_t bi = 0; bi < bodies_.size(); ++bi) {
    const Body& b = bodies_[bi];
    const std::vector<int>& chain = b.chain;
    const size_t m = chain.size();
    if (m == 0) continue;
    const S mass(b.mass);
    CalcPointJacobian(f, static_cast<int>(bi), FromEigen<S>(b.com), &Jc);
    CalcRotationJacobian(f, static_cast<int>(bi), &Jw);
    std::vector<Vec3<S>> IJw(m);
    for (size_t c = 0; c < m; ++c) IJw[c] = Mul(b.inertia, Jw[c]);
    if (M)
      for (size_t x = 0; x < m; ++x)
        for (size_t y = 0; y < m; ++y)
          (*M)[chain[x] * n + chain[y]] +=
              mass * (x == y ? SquaredNorm(Jc[x]) : Dot(Jc[x], Jc[y])) + Dot(Jw[x], IJw[y]);
    const Vec3<S>& G = f.gravity[bi];
    if (g)
      for (size_t x = 0; x < m; ++x) (*g)[chain[x]] -= mass * Dot(G, Jc[x]);
    if (!dg && !gamma && !dM) continue;
    CalcJacobianHessian(f, static_cast<int>(bi), Jc, &Hc);
    if (dg)
      for (size_t x = 0; x < m; ++x)
        for (size_t y = 0; y < m; ++y) (*dg)[chain[x] * n + chain[y]] -= mass * Dot(G, Hc[x * m + y]);
    if (!gamma && !dM) continue;
    CalcRotationHessian(f, static_cast<int>(bi), &Hw);
    if (dM)
      for (size_t k = 0; k < m; ++k) {
        // The body's inertia turns with it: in its frame the rotation
        // Jacobian's columns change by dJ_w,x/dq_k - J_w,k x J_w,x.
        std::vector<Vec3<S>> dJw(m);
        for (size_t x = 0; x < m; ++x) dJw[x] = Sub(Hw[x * m + k], Cross(Jw[k], Jw[x]));
        for (size_t x = 0; x < m; ++x)
          for (size_t y = 0; y < m; ++y)
            (*dM)[(chain[k] * n + chain[x]) * n + chain[y]] +=
                mass * (Dot(Hc[x * m + k], Jc[y]) + Dot(Jc[x], Hc[y * m + k])) +
                Dot(dJw[x], IJw[y]) + Dot(Jw[x], Mul(b.inertia, dJw[y]));
      }
    if (!gamma) continue;
    for (size_t r = 0; r < m; ++r)
      for (size_t i = 0; i < m; ++i)
        for (size_t j = 0; j < m; ++j) {
          // Gamma_r,ij: the centre of mass's and the rotation's bias
          // accelerations d J_j / d q_i, and the gyroscopic w x I w.
          const S term = mass * Dot(Jc[r], Hc[j * m + i]) + Dot(Jw[r], Mul(b.inertia, Hw[j * m + i])) +
                         Dot(Jw[r], Cross(Jw[i], IJw[j]));
          (*gamma)[(chain[r] * n + chain[i]) * n + chain[j]] += term;
        }
  }
}

// Instantiates the templates for S (at namespace apverify::model).
#define APVERIFY_FRAME_DYNAMICS(S)                                                              \
  template void FrameDynamics::CalcFrames<S>(const Joints<S>&, Frames<S>*) const;               \
  template void FrameDynamics::CalcPointJacobian<S>(const Frames<S>&, int, const Vec3<S>&,      \
                                                    std::vector<Vec3<S>>*) const;               \
  template void FrameDynamics::CalcRotationJacobian<S>(const Frames<S>&, int,                   \
                                                       std::vector<Vec3<S>>*) const;            \
  template void FrameDynamics::CalcJacobianHessian<S>(                                          \
      const Frames<S>&, int, const std::vector<Vec3<S>>&, std::vector<Vec3<S>>*) const;         \
  template void FrameDynamics::CalcRotationHessian<S>(const Frames<S>&, int,                    \
                                                      std::vector<Vec3<S>>*) const;             \
  template void FrameDynamics::CalcTerms<S>(const Frames<S>&, std::vector<S>*, std::vector<S>*, \
                                            std::vector<S>*, std::vector<S>*, std::vector<S>*) const;
}  // namespace apverify::model
