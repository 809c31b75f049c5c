// The acceleration bounds the continuous-time distance bound rests on
// (docs/distance_bound.md): the proven one from the verified enclosure where
// its premises are shown, the end stops' share where a range may be reached,
// and the check of assumption A3 where it is used.
#include <algorithm>
#include <cmath>

#include "analysis/certification/distance_bound.h"
#include "analysis/certification/distance_bound_sample.h"

namespace apverify::analysis {

void ContinuousDistanceBound::SpeedBounds(const Sample& a, const Sample& b, double h) {
  for (int j = 0; j < n_; ++j)
    W_[j] = std::abs(a.state.qdot[j] + b.state.qdot[j]) / 2 + A_[j] * h / 2;
}

bool ContinuousDistanceBound::ProvenAccelerations(const Sample& a, double h) {
  const double a_q = options_.proven_acceleration;
  if (!std::isfinite(a_q) || !(options_.free_power_rate >= 0) || !(options_.energy_limit > 0))
    return false;
  // d sqrt(T)/dt <= W / sqrt(2) with no stop force (qdot^T (f - g) <=
  // sqrt(2 T) W; c does no work, damping only removes energy): T stays below
  // (sqrt(T_a) + W h / sqrt(2))^2. T_a in double with a relative margin.
  model_.SetState(a.state.q, a.state.qdot, data_.get());
  model_.CalcMassMatrix(*data_, &M_a_);
  const double T_a = 0.5 * a.state.qdot.dot(M_a_ * a.state.qdot) * (1 + 1e-9);
  const double root = std::sqrt(std::max(0.0, T_a)) + options_.free_power_rate * h / std::sqrt(2.0);
  if (!(root * root < options_.energy_limit)) return false;
  // |qddot_j| <= a_q: q_j stays within |qdot_j(a)| h + a_q h^2 / 2 of q_j(a),
  // strictly inside the range (no stop force anywhere in the interval).
  for (int j = 0; j < n_; ++j) {
    const model::Dof& dof = model_.dofs()[j];
    const double reach = std::abs(a.state.qdot[j]) * h + 0.5 * a_q * h * h;
    if (!(a.state.q[j] + reach < dof.upper && a.state.q[j] - reach > dof.lower)) return false;
  }
  A_.setConstant(a_q);
  return true;
}

bool ContinuousDistanceBound::StopAccelerations(const Sample& a, const Sample& b, double h) {
  // Over the interval q_j stays within (q_a + q_b -+ W_j h) / 2 of both ends.
  bool any = false;
  for (int j = 0; j < n_; ++j) {
    const model::Dof& dof = model_.dofs()[j];
    const double hi = (a.state.q[j] + b.state.q[j] + W_[j] * h) / 2;
    const double lo = (a.state.q[j] + b.state.q[j] - W_[j] * h) / 2;
    if (hi > dof.upper || lo < dof.lower) any = true;
  }
  if (!any) return false;
  if (!m_inv_valid_) {
    model_.SetState(a.state.q, a.state.qdot, data_.get());
    model_.CalcMassMatrix(*data_, &M_);
    llt_.compute(M_);
    M_inv_.setIdentity();
    llt_.solveInPlace(M_inv_);
    m_inv_valid_ = true;
  }
  A_ = A0_;
  const double kappa = options_.acceleration_margin;
  for (int j = 0; j < n_; ++j) {
    const model::Dof& dof = model_.dofs()[j];
    const double hi = (a.state.q[j] + b.state.q[j] + W_[j] * h) / 2;
    const double lo = (a.state.q[j] + b.state.q[j] - W_[j] * h) / 2;
    const double x = std::max({0.0, hi - dof.upper, dof.lower - lo});
    if (x <= 0) continue;
    // |f_stop| = k x (1 + d |qdot|) at most (model::RobotModel::CalcStopForce).
    const double F = dof.stop_stiffness * x * (1 + dof.stop_dissipation * W_[j]);
    for (int i = 0; i < n_; ++i) A_[i] += kappa * std::abs(M_inv_(i, j)) * F;
  }
  return true;
}

void ContinuousDistanceBound::CheckA3(const Sample& a, const Sample& b) {
  // A3 where the bound used it: at the midpoint of every assumed
  // (sub-)interval, on the trajectory re-integrated from a under the held
  // command, |qddot_j| against that (sub-)interval's own A_j. The assumed
  // ones come from one level of the refinement: n0 equal sub-intervals.
  const double h = b.state.t - a.state.t;
  if (!(h > 0) || assumed_.empty()) return;
  const double span = assumed_.front().t1 - assumed_.front().t0;
  const int n0 = std::max(1, static_cast<int>(std::lround(h / span)));
  const int n = 2 * n0;  // sample i (time a + (i + 1) h / n): sub-interval m's midpoint at i = 2 m
  if (!resampler_.Resample(a.state, b.state, true, n)) {
    ++r_.a3_checks;  // no trajectory to check it on: counted against it
    ++r_.a3_breaches;
    return;
  }
  Eigen::VectorXd acc(n_);
  for (const Assumed& x : assumed_) {
    const int m = std::clamp(static_cast<int>(std::lround((x.t0 - a.state.t) / span)), 0, n0 - 1);
    const int i = 2 * m;
    resampler_.CalcAcceleration(resampler_.q().col(i), resampler_.qdot().col(i), a.state.f_applied,
                                &acc);
    for (int j = 0; j < n_; ++j) {
      ++r_.a3_checks;
      r_.a3_breaches += !(std::abs(acc[j]) <= x.A[j]);
    }
  }
}

}  // namespace apverify::analysis
