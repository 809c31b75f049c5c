// The collision bodies' bounds of box_terms.h over a box: their hull
// vertices' speeds, accelerations and Jacobians' Lipschitz constants.
// Compiled with -frounding-math (apverify_interval_flags); called inside
// EvaluateBoxWith's RoundingGuard.
#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "analysis/bounds/affine.h"
#include "analysis/bounds/box_matrix.h"
#include "analysis/bounds/box_terms.h"
#include "analysis/bounds/linalg.h"
#include "analysis/bounds/taylor2.h"
#include "model/interval.h"

namespace apverify::analysis::bounds {

using model::Vec3;

template <class F>
void BoxTerms::BodyBoundsWith(const model::FrameDynamics::Frames<F>& f,
                              const std::vector<F>& K_inv, const FastInterval& F_bound,
                              const std::vector<char>& active, const Estimates& est,
                              std::vector<double>* upper_out) const {
  using I = FastInterval;
  using FMatrix = std::vector<F>;
  const int n = n_;
  const int nb = static_cast<int>(collision_bodies_.size());
  std::vector<double>& upper = *upper_out;
  const I two_E = I(2) * I(energy_);
  // The collision bodies' hull vertices (their accelerations use F). A
  // point's Jacobian is affine in the point, J(p)^T = J(0)^T + sum_m p_m G_m
  // (G_m's column c: a_c x e_m for a revolute dof, 0 for a prismatic one), and
  // so are Y(p) = K^-1 J(p)^T and the Hessian H(p): per body, the pieces are
  // computed once, and tr(J M^-1 J^T) = |Y(p)|_F^2 >= lambda_max and |H(p)|^2
  // are quadratics in p with interval coefficients, cheap per vertex. The
  // eigenvalue test runs only where the trace does not already settle it.
  std::vector<Vec3<F>> J0, Gm[3], H0, Hm[3];
  std::vector<F> Jt(3 * n);
  FMatrix Y0, Ym[3], Yp(3 * n), A;
  std::vector<model::Interval> Ai;  // A(p) = J(p) M^-1 J(p)^T, entrywise
  std::vector<std::pair<double, int>> order;
  for (int slot = 0; slot < nb; ++slot) {
    const bool speed_on = active[BodyObjective(slot, kSpeed)];
    const bool accel_on = active[BodyObjective(slot, kAccel)];
    const bool lip_on = active[BodyObjective(slot, kJacobianLipschitz)];
    if (!speed_on && !accel_on && !lip_on) continue;
    const int frame = slot_frame_[slot];
    const std::vector<int>& chain = frames_.bodies()[frame].chain;
    const size_t m = chain.size();
    frames_.CalcPointJacobian(f, frame, {F(0), F(0), F(0)}, &J0);
    for (int e = 0; e < 3; ++e) {
      Gm[e].assign(m, {F(0), F(0), F(0)});
      for (size_t c = 0; c < m; ++c) {
        if (model_.dofs()[chain[c]].type != model::JointType::kRevolute) continue;
        const Vec3<F>& ax = f.axis[frame][c];
        Vec3<F>& g_c = Gm[e][c];  // a_c x e_m
        const int e1 = (e + 1) % 3, e2 = (e + 2) % 3;
        g_c[e1] = ax[e2];
        g_c[e2] = -ax[e1];
      }
    }
    const auto transpose = [&](const std::vector<Vec3<F>>& cols, FMatrix* out) {
      std::fill(Jt.begin(), Jt.end(), F(0));
      for (size_t c = 0; c < m; ++c)
        for (int x = 0; x < 3; ++x) Jt[x * n + pos_[chain[c]]] = cols[c][x];
      LowerTimes<F>(K_inv, n, Jt, 3, out);
    };
    const auto inner = [&](const FMatrix& X, const FMatrix& Z) {
      F s(0);
      for (size_t e = 0; e < X.size(); ++e) s += X[e] * Z[e];
      return s.Range();
    };
    // Quadratic in p: q00 + 2 sum_m p_m q0m + sum_ml p_m p_l qml.
    I tq[4][4];
    transpose(J0, &Y0);
    for (int e = 0; e < 3; ++e) transpose(Gm[e], &Ym[e]);
    const FMatrix* Ys[4] = {&Y0, &Ym[0], &Ym[1], &Ym[2]};
    for (int u = 0; u < 4; ++u)
      for (int w = u; w < 4; ++w) tq[u][w] = tq[w][u] = inner(*Ys[u], *Ys[w]);
    // A(p)'s entries likewise: aq[x][y][u][w] = <Y_u's column x, Y_w's column y>.
    I aq[3][3][4][4];
    for (int x = 0; x < 3; ++x)
      for (int y = 0; y <= x; ++y)
        for (int u = 0; u < 4; ++u)
          for (int w = 0; w < 4; ++w) {
            F t(0);
            for (int r = 0; r < n; ++r) t += (*Ys[u])[r * 3 + x] * (*Ys[w])[r * 3 + y];
            aq[x][y][u][w] = aq[y][x][w][u] = t.Range();
          }
    I hq[4][4];
    if (lip_on) {
      frames_.CalcJacobianHessian(f, frame, J0, &H0);
      for (int e = 0; e < 3; ++e) frames_.CalcJacobianHessian(f, frame, Gm[e], &Hm[e]);
      const std::vector<Vec3<F>>* Hs[4] = {&H0, &Hm[0], &Hm[1], &Hm[2]};
      for (int u = 0; u < 4; ++u)
        for (int w = u; w < 4; ++w) {
          F s(0);
          for (size_t e = 0; e < Hs[u]->size(); ++e)
            for (int x = 0; x < 3; ++x) s += (*Hs[u])[e][x] * (*Hs[w])[e][x];
          hq[u][w] = hq[w][u] = s.Range();
        }
    }
    const auto quadratic = [](const I (&q)[4][4], const Eigen::Vector3d& p) {
      const I c[4] = {I(1), I(p[0]), I(p[1]), I(p[2])};
      I s(0);
      for (int u = 0; u < 4; ++u)
        for (int w = 0; w < 4; ++w) s += c[u] * c[w] * q[u][w];
      return s;
    };
    // Vertices by their centre's lambda, largest first.
    order.clear();
    for (int p : slot_points_[slot]) order.push_back({-est.point_lambda[p], p});
    std::sort(order.begin(), order.end());
    double speed = 0, accel = 0, lip = 0;
    for (const auto& [key, p] : order) {
      const Eigen::Vector3d& pv = points_[p].p;
      if (lip_on) lip = std::max(lip, SqrtUp(quadratic(hq, pv)));
      if (!speed_on && !accel_on) continue;
      const double trace = std::max(0.0, quadratic(tq, pv).sup());
      const bool may_raise = (speed_on && CGAL::sqrt(two_E * I(trace)).sup() > speed) ||
                             (accel_on && (CGAL::sqrt(I(trace)) * F_bound).sup() > accel);
      if (!may_raise) continue;
      Ai.resize(9);
      for (int x = 0; x < 3; ++x)
        for (int y = 0; y <= x; ++y) {
          const I v = quadratic(aq[x][y], pv);
          Ai[x * 3 + y] = Ai[y * 3 + x] = model::Interval(v.inf(), v.sup());
        }
      double lam_up = std::min(trace, LambdaMaxUpperBound(Ai, 3, est.point_lambda[p], 6));
      const auto raises = [&](double l) {
        const I lam(std::max(0.0, l));
        return (speed_on && CGAL::sqrt(two_E * lam).sup() > speed) ||
               (accel_on && (CGAL::sqrt(lam) * F_bound).sup() > accel);
      };
      if (raises(lam_up)) {
        // Still the box's largest so far: the forms' own Gram matrix, which
        // keeps how A's entries move together.
        for (int e = 0; e < 3 * n; ++e)
          Yp[e] = Y0[e] + F(pv[0]) * Ym[0][e] + F(pv[1]) * Ym[1][e] + F(pv[2]) * Ym[2][e];
        Gram<F>(Yp, n, 3, &A);
        lam_up = std::min(lam_up, LambdaMaxUpperBound(A, 3, est.point_lambda[p], 4));
      }
      const I lam(std::max(0.0, lam_up));
      speed = std::max(speed, CGAL::sqrt(two_E * lam).sup());
      accel = std::max(accel, (CGAL::sqrt(lam) * F_bound).sup());
    }
    if (speed_on) upper[BodyObjective(slot, kSpeed)] = speed;
    if (accel_on) upper[BodyObjective(slot, kAccel)] = accel;
    if (lip_on) upper[BodyObjective(slot, kJacobianLipschitz)] = lip;
  }
}

template void BoxTerms::BodyBoundsWith<Taylor2>(const model::FrameDynamics::Frames<Taylor2>&,
                                                const std::vector<Taylor2>&, const FastInterval&,
                                                const std::vector<char>&, const Estimates&,
                                                std::vector<double>*) const;
template void BoxTerms::BodyBoundsWith<Affine>(const model::FrameDynamics::Frames<Affine>&,
                                               const std::vector<Affine>&, const FastInterval&,
                                               const std::vector<char>&, const Estimates&,
                                               std::vector<double>*) const;

}  // namespace apverify::analysis::bounds
