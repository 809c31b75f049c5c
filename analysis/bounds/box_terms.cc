// The quantities of box_terms.h at a configuration (double) and over a box
// (intervals). Compiled with -frounding-math (apverify_interval_flags).
#include "analysis/bounds/box_terms.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "analysis/bounds/affine.h"
#include "analysis/bounds/box_matrix.h"
#include "analysis/bounds/linalg.h"
#include "analysis/bounds/taylor2.h"
#include "model/interval.h"

namespace apverify::analysis::bounds {
namespace {

using model::FrameDynamics;
using model::Interval;
using model::Vec3;

constexpr int kMaxVertexDofs = 8;  // the actuator box's 2^n vertices enumerated up to here

using I = FastInterval;

// A revolute joint's sine and cosine over the box q = c + rho eps, from
// their values over the box and at its centre: Taylor's polynomial at c
// with Lagrange's remainder (xi in the box), to the form's order.
void JointForms(const I& s_c, const I& c_c, const I& s_box, const I& c_box, const I& rho, int k,
                Affine* sin_q, Affine* cos_q) {
  // sin q = sin c + cos c (q - c) - sin(xi) (q - c)^2 / 2, cos likewise.
  const I half_sq = I(0, (rho * rho / I(2)).sup());
  *sin_q = Affine::Variable(s_c, c_c * rho, I(0), k, -(s_box * half_sq));
  *cos_q = Affine::Variable(c_c, -(s_c * rho), I(0), k, -(c_box * half_sq));
}
void JointForms(const I& s_c, const I& c_c, const I& s_box, const I& c_box, const I& rho, int k,
                Taylor2* sin_q, Taylor2* cos_q) {
  // sin q = sin c + cos c (q - c) - sin c (q - c)^2 / 2 - cos(xi) (q - c)^3 / 6,
  // cos q = cos c - sin c (q - c) - cos c (q - c)^2 / 2 + sin(xi) (q - c)^3 / 6.
  const I rho2 = rho * rho;
  const I cube = I(-1, 1) * (rho2 * rho / I(6));
  *sin_q = Taylor2::Variable(s_c, c_c * rho, -(s_c * rho2) / I(2), k, c_box * cube);
  *cos_q = Taylor2::Variable(c_c, -(s_c * rho), -(c_c * rho2) / I(2), k, s_box * cube);
}

// M, g and Gamma in the elimination order: entry i of the result is dof
// order[i]'s.
template <class T>
void Reorder(const std::vector<int>& order, std::vector<T>* M, std::vector<T>* g,
             std::vector<T>* gamma) {
  const int n = static_cast<int>(order.size());
  if (M) {
    std::vector<T> out(n * n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) out[i * n + j] = (*M)[order[i] * n + order[j]];
    *M = std::move(out);
  }
  if (g) {
    std::vector<T> out(n);
    for (int i = 0; i < n; ++i) out[i] = (*g)[order[i]];
    *g = std::move(out);
  }
  if (gamma && !gamma->empty()) {
    std::vector<T> out(n * n * n);
    for (int r = 0; r < n; ++r)
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j)
          out[(r * n + i) * n + j] = (*gamma)[(order[r] * n + order[i]) * n + order[j]];
    *gamma = std::move(out);
  }
}

}  // namespace

BoxAngles EncloseBoxAngles(const model::RobotModel& model, const double* lo, const double* hi) {
  const int n = model.num_dofs();
  BoxAngles a;
  a.centre.resize(n);
  a.sin_box.assign(n, Interval(0));
  a.cos_box.assign(n, Interval(1));
  a.sin_centre.assign(n, Interval(0));
  a.cos_centre.assign(n, Interval(1));
  for (int k = 0; k < n; ++k) {
    a.centre[k] = 0.5 * (lo[k] + hi[k]);
    if (model.dofs()[k].type != model::JointType::kRevolute) continue;
    model::EncloseSinCos(lo[k], hi[k], &a.sin_box[k], &a.cos_box[k]);
    model::EncloseSinCos(a.centre[k], a.centre[k], &a.sin_centre[k], &a.cos_centre[k]);
  }
  return a;
}

template <class F>
model::FrameDynamics::Joints<F> JointFormsOverBox(const model::RobotModel& model, const double* lo,
                                                  const double* hi, const BoxAngles& a) {
  const int n = model.num_dofs();
  const auto fast = [](const Interval& x) { return I(x.inf(), x.sup()); };
  model::FrameDynamics::Joints<F> joints;
  joints.sin.assign(n, F(0));
  joints.cos.assign(n, F(1));
  joints.q.assign(n, F(0));
  for (int k = 0; k < n; ++k) {
    const double c = a.centre[k];
    const I rho(CGAL::max(I(hi[k]) - I(c), I(c) - I(lo[k])).sup());
    if (model.dofs()[k].type == model::JointType::kRevolute)
      JointForms(fast(a.sin_centre[k]), fast(a.cos_centre[k]), fast(a.sin_box[k]),
                 fast(a.cos_box[k]), rho, k, &joints.sin[k], &joints.cos[k]);
    else
      joints.q[k] = F::Variable(I(c), rho, I(0), k, I(0));
  }
  return joints;
}
template model::FrameDynamics::Joints<Affine> JointFormsOverBox<Affine>(
    const model::RobotModel&, const double*, const double*, const BoxAngles&);
template model::FrameDynamics::Joints<Taylor2> JointFormsOverBox<Taylor2>(
    const model::RobotModel&, const double*, const double*, const BoxAngles&);

BoxTerms::BoxTerms(const model::RobotModel& model, double energy)
    : model_(model), frames_(model), energy_(energy), n_(model.num_dofs()) {
  if (!(energy > 0) || !std::isfinite(energy))
    throw std::invalid_argument("BoxTerms: the energy must be finite and > 0");
  std::set<int> in_pairs;
  for (const auto& [a, b] : model.collision_pairs()) in_pairs.insert(a), in_pairs.insert(b);
  for (int body : in_pairs) {
    const int frame = frames_.FindBody(body);
    if (frame < 0) continue;  // of the fixed base: it does not move
    const auto& pts = frames_.bodies()[frame].points;
    if (pts.empty()) continue;
    const int slot = static_cast<int>(collision_bodies_.size());
    collision_bodies_.push_back(body);
    slot_frame_.push_back(frame);
    slot_points_.emplace_back();
    for (const Eigen::Vector3d& p : pts) {
      slot_points_.back().push_back(static_cast<int>(points_.size()));
      points_.push_back({slot, frame, p});
    }
  }
  num_objectives_ = kNumFixed + kNumPerBody * static_cast<int>(collision_bodies_.size());
  // The factors of M eliminate the dofs leaves first (the reverse of the
  // tree's order, parents before children): a leaf's row of the factor
  // then involves only the dofs below it, so the factor of a box stays as
  // local as the chain (root first, a change of the boom's inertia would
  // reach the shovel's row through every pivot between them).
  for (int k = n_ - 1; k >= 0; --k) order_.push_back(k);
  pos_.assign(n_, 0);
  for (int i = 0; i < n_; ++i) pos_[order_[i]] = i;
  effort_.resize(n_);
  damping_.resize(n_);
  for (int i = 0; i < n_; ++i) {
    effort_[i] = model.dofs()[order_[i]].effort;
    damping_[i] = model.dofs()[order_[i]].damping;
  }
}

BoxTerms::~BoxTerms() = default;

std::string BoxTerms::ObjectiveName(int j) const {
  static const char* fixed[] = {"v_q", "P", "a_q", "L_g"};
  static const char* body[] = {"speed", "accel", "L_J"};
  if (j < kNumFixed) return fixed[j];
  j -= kNumFixed;
  return std::string(body[j % kNumPerBody]) + "(" +
         model_.description().bodies[collision_bodies_[j / kNumPerBody]].name + ")";
}

bool BoxTerms::EvaluatePoint(const Eigen::Ref<const Eigen::VectorXd>& q,
                             std::vector<double>* values, Estimates* est,
                             bool with_points) const {
  const int n = n_;
  const double E = energy_;
  FrameDynamics::Frames<double> f;
  frames_.CalcFrames(frames_.JointsAt(q), &f);
  std::vector<double> M, g, dg, gamma;
  frames_.CalcTerms(f, &M, &g, &dg, &gamma);
  Reorder(order_, &M, &g, &gamma);
  const Eigen::MatrixXd Mm =
      Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
          M.data(), n, n);
  const Eigen::MatrixXd Ms = 0.5 * (Mm + Mm.transpose());
  const Eigen::LLT<Eigen::MatrixXd> llt(Ms);
  if (llt.info() != Eigen::Success) return false;
  const Eigen::MatrixXd L_inv = llt.matrixL().solve(Eigen::MatrixXd::Identity(n, n));
  const Eigen::Map<const Eigen::VectorXd> gv(g.data(), n);
  est->lambda_min =
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Ms, Eigen::EigenvaluesOnly).eigenvalues()[0];
  if (!(est->lambda_min > 0)) return false;
  // W over the actuator box's vertices (the triangle inequality beyond 8 dofs).
  double W = 0;
  if (n <= kMaxVertexDofs) {
    for (long c = 0; c < (1L << n); ++c) {
      Eigen::VectorXd w = -gv;
      for (int k = 0; k < n; ++k) w[k] += (c >> k) & 1 ? effort_[k] : -effort_[k];
      W = std::max(W, (L_inv * w).norm());
    }
  } else {
    for (int k = 0; k < n; ++k) W += (effort_[k] + std::abs(gv[k])) * L_inv.col(k).norm();
  }
  // C_u: each r's quadratic form Q_r in z = L^T qdot.
  std::vector<Eigen::MatrixXd> Z(n);
  for (int i = 0; i < n; ++i) {
    Eigen::MatrixXd G(n, n);
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k)
        G(j, k) = 0.5 * (gamma[(i * n + j) * n + k] + gamma[(i * n + k) * n + j]);
    Z[i] = L_inv * G * L_inv.transpose();
  }
  est->q_norm.assign(n, 0);
  double sum = 0;
  for (int r = 0; r < n; ++r) {
    Eigen::MatrixXd Q = Eigen::MatrixXd::Zero(n, n);
    for (int i = 0; i <= r; ++i) Q += L_inv(r, i) * Z[i];
    const Eigen::VectorXd ev =
        Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Q, Eigen::EigenvaluesOnly).eigenvalues();
    est->q_norm[r] = std::max(std::abs(ev[0]), std::abs(ev[n - 1]));
    sum += est->q_norm[r] * est->q_norm[r];
  }
  const double C_u = std::sqrt(sum);
  est->d_norm = std::max(
      0.0, Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(
               L_inv * damping_.asDiagonal() * L_inv.transpose(), Eigen::EigenvaluesOnly)
               .eigenvalues()[n - 1]);
  const double F = W + 2 * E * C_u + std::sqrt(2 * E) * est->d_norm;
  std::vector<double>& v = *values;
  v.assign(num_objectives_, 0);
  v[kVq] = std::sqrt(2 * E / est->lambda_min);
  v[kPower] = std::sqrt(2 * E) * W;
  v[kAq] = F / std::sqrt(est->lambda_min);
  v[kGravityLipschitz] = Eigen::Map<const Eigen::VectorXd>(dg.data(), n * n).norm();
  // The vertices of the collision bodies.
  est->point_lambda.assign(points_.size(), 0);
  std::vector<Vec3<double>> J, H;
  for (size_t p = 0; with_points && p < points_.size(); ++p) {
    const Point& pt = points_[p];
    const std::vector<int>& chain = frames_.bodies()[pt.frame].chain;
    frames_.CalcPointJacobian(f, pt.frame, {pt.p[0], pt.p[1], pt.p[2]}, &J);
    Eigen::MatrixXd Jt = Eigen::MatrixXd::Zero(n, 3);  // J^T
    for (size_t c = 0; c < chain.size(); ++c)
      for (int x = 0; x < 3; ++x) Jt(pos_[chain[c]], x) = J[c][x];
    const Eigen::MatrixXd Y = L_inv * Jt;
    const Eigen::Matrix3d A = Y.transpose() * Y;
    const double lambda = std::max(
        0.0, Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(A, Eigen::EigenvaluesOnly).eigenvalues()[2]);
    est->point_lambda[p] = lambda;
    frames_.CalcJacobianHessian(f, pt.frame, J, &H);
    double h2 = 0;
    for (const Vec3<double>& h : H) h2 += h[0] * h[0] + h[1] * h[1] + h[2] * h[2];
    double& speed = v[BodyObjective(pt.slot, kSpeed)];
    double& accel = v[BodyObjective(pt.slot, kAccel)];
    double& lip = v[BodyObjective(pt.slot, kJacobianLipschitz)];
    speed = std::max(speed, std::sqrt(2 * E * lambda));
    accel = std::max(accel, std::sqrt(lambda) * F);
    lip = std::max(lip, std::sqrt(h2));
  }
  return true;
}

template <class Form>
void BoxTerms::EvaluateBoxWith(const double* lo, const double* hi, const std::vector<char>& active,
                               const Estimates& est, std::vector<double>* upper_out) const {
  using F = Form;
  using FMatrix = std::vector<F>;
  const int n = n_;
  std::vector<double>& upper = *upper_out;
  const int nb = static_cast<int>(collision_bodies_.size());
  const auto any = [&](int first, int count, int stride) {
    for (int k = 0; k < count; ++k)
      if (active[first + k * stride]) return true;
    return false;
  };
  const bool need_accel = active[kAq] || any(kNumFixed + kAccel, nb, kNumPerBody);
  const bool need_dg = active[kGravityLipschitz];
  // Sines and cosines over the box and at its centre, by MPFR (before the
  // rounding mode changes).
  const BoxAngles angles = EncloseBoxAngles(model_, lo, hi);
  RoundingGuard guard;
  const I E(energy_);
  const I two_E = I(2) * E;
  const I sqrt_two_E = CGAL::sqrt(two_E);
  const FrameDynamics::Joints<F> joints = JointFormsOverBox<F>(model_, lo, hi, angles);
  FrameDynamics::Frames<F> f;
  frames_.CalcFrames(joints, &f);
  FMatrix M, g, dg, gamma;
  frames_.CalcTerms(f, &M, &g, need_dg ? &dg : nullptr, need_accel ? &gamma : nullptr);
  Reorder(order_, &M, &g, need_accel ? &gamma : nullptr);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < i; ++j) M[j * n + i] = M[i * n + j];
  const auto fail = [&] {
    for (int j = 0; j < num_objectives_; ++j)
      if (active[j]) upper[j] = INFINITY;
  };
  // Preconditioned by C = L_c^-1 (L_c the Cholesky factor of M at the box's
  // centre, in double): N = C M C^T lies near the identity, where M's own
  // factorisation would spread (the slew's inertia is 200 times the
  // shovel's). M = K K^T with K = C^-1 L_N: K^-1 = L_N^-1 C stands for L^-1
  // below (every quantity is the same for any K with K K^T = M), and
  // M - s I is positive definite iff N - s C C^T is.
  Eigen::MatrixXd Mc(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const I x = M[i * n + j].centre();
      Mc(i, j) = 0.5 * (x.inf() + x.sup());
    }
  const Eigen::LLT<Eigen::MatrixXd> llt_c(Mc);
  if (llt_c.info() != Eigen::Success) return fail();
  const Eigen::MatrixXd C = llt_c.matrixL().solve(Eigen::MatrixXd::Identity(n, n));
  FMatrix CM(n * n), N(n * n), P(n * n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      F s(0);
      for (int k = 0; k <= i; ++k) s += F(C(i, k)) * M[k * n + j];
      CM[i * n + j] = s;
    }
  for (int i = 0; i < n; ++i)
    for (int j = 0; j <= i; ++j) {
      F s(0);
      I p(0);
      for (int k = 0; k <= j; ++k) {
        s += CM[i * n + k] * F(C(j, k));
        p += I(C(i, k)) * I(C(j, k));
      }
      N[i * n + j] = N[j * n + i] = s;
      P[i * n + j] = P[j * n + i] = F(p);
    }
  const double lambda_lo = LambdaMinLowerBound(N, n, est.lambda_min, 12, &P);
  if (!(lambda_lo > 0)) return fail();
  // K^-1 = L_N^-1 C: M = K K^T, so every quantity below may use it for L^-1
  // (|K^-1 w|^2 = w^T M^-1 w, K^-1 J^T's Gram matrix is J M^-1 J^T, ...).
  FMatrix L_N, L_N_inv, K_inv(n * n, F(0));
  CholeskyTest(N, n, 0, &L_N);
  InverseLowerTriangular(L_N, n, &L_N_inv);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j <= i; ++j) {
      F s(0);
      for (int k = j; k <= i; ++k) s += L_N_inv[i * n + k] * F(C(k, j));
      K_inv[i * n + j] = s;
    }
  const I lambda(lambda_lo);
  if (active[kVq]) upper[kVq] = CGAL::sqrt(two_E / lambda).sup();
  if (need_dg) {
    F s(0);
    for (const F& x : dg) s += Square(x);
    upper[kGravityLipschitz] = SqrtUp(s.Range());
  }
  // W: the largest sqrt((f - g)^T M^-1 (f - g)) over the actuator box's
  // vertices (beyond 8 dofs: sum_k (effort_k + |g_k|) sqrt((M^-1)_kk), the
  // triangle inequality).
  double W2 = 0;
  if (n <= kMaxVertexDofs) {
    std::vector<F> w(n);
    for (long v = 0; v < (1L << n); ++v) {
      for (int k = 0; k < n; ++k) w[k] = F((v >> k) & 1 ? effort_[k] : -effort_[k]) - g[k];
      F s(0);
      for (int r = 0; r < n; ++r) {
        F y(0);
        for (int k = 0; k <= r; ++k) y += K_inv[r * n + k] * w[k];
        s += Square(y);
      }
      W2 = std::max(W2, s.Upper());
    }
  } else {
    I s(0);
    for (int k = 0; k < n; ++k) {
      F col(0);  // (M^-1)_kk = |K^-1 e_k|^2
      for (int r = k; r < n; ++r) col += Square(K_inv[r * n + k]);
      s += (I(effort_[k]) + I(CGAL::magnitude(g[k].Range()))) * I(SqrtUp(col.Range()));
    }
    W2 = CGAL::square(s).sup();
  }
  const I W(SqrtUp(I(W2)));
  if (active[kPower]) upper[kPower] = (sqrt_two_E * W).sup();
  I F_bound(0);  // |K^-1 (f - g - c - D qdot)| <= F, where needed
  if (need_accel) {
    // C_u from the quadratic forms Q_r = sum_i (K^-1)_ri K^-1 Gamma_i K^-T,
    // (the bound holds for any factor K of M).
    std::vector<FMatrix> Z(n);
    FMatrix G(n * n), T;
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j)
        for (int k = 0; k < n; ++k)
          G[k * n + j] = (gamma[(i * n + j) * n + k] + gamma[(i * n + k) * n + j]) * F(0.5);
      LowerTimes<F>(K_inv, n, G, n, &T);            // T = K^-1 G (G symmetric: G^T rows)
      FMatrix Tt(n * n);
      for (int r = 0; r < n; ++r)
        for (int k = 0; k < n; ++k) Tt[r * n + k] = T[r * n + k];
      LowerTimes<F>(K_inv, n, Tt, n, &Z[i]);        // Z = K^-1 T^T = K^-1 G K^-T (transposed: symmetric)
    }
    I sum(0);
    FMatrix Q(n * n);
    for (int r = 0; r < n; ++r) {
      std::fill(Q.begin(), Q.end(), F(0));
      for (int i = 0; i <= r; ++i)
        for (int e = 0; e < n * n; ++e) Q[e] += K_inv[r * n + i] * Z[i][e];
      sum += CGAL::square(I(SymmetricNormUpperBound(Q, n, est.q_norm[r], 4)));
    }
    const I C_u = CGAL::sqrt(sum);
    // D_u = lambda_max(D^1/2 M^-1 D^1/2), the same as K^-1 D K^-T's.
    // D_u = lambda_max(K^-1 D K^-T).
    FMatrix B(n * n);
    for (int r = 0; r < n; ++r)
      for (int col = 0; col <= r; ++col) {
        F s(0);
        for (int k = 0; k <= col; ++k) s += K_inv[r * n + k] * F(damping_[k]) * K_inv[col * n + k];
        B[r * n + col] = B[col * n + r] = s;
      }
    const I D_u(std::max(0.0, LambdaMaxUpperBound(B, n, est.d_norm, 6)));
    F_bound = W + two_E * C_u + sqrt_two_E * D_u;
    if (active[kAq]) upper[kAq] = (F_bound / CGAL::sqrt(lambda)).sup();
  }
  BodyBoundsWith<F>(f, K_inv, F_bound, active, est, upper_out);
}

void BoxTerms::EvaluateBox(const double* lo, const double* hi, const std::vector<char>& active,
                           const Estimates& est, std::vector<double>* upper) const {
  if (n_ <= Taylor2::kMaxSymbols)
    EvaluateBoxWith<Taylor2>(lo, hi, active, est, upper);
  else
    EvaluateBoxWith<Affine>(lo, hi, active, est, upper);
}

}  // namespace apverify::analysis::bounds
