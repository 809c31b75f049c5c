#include "analysis/certification/energy_error.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace apverify::analysis {

EnergyErrorBound::EnergyErrorBound(const model::RobotModel& model, const ApPlusParams& params,
                                   double distance_agreement)
    : model_(model),
      p_(params),
      distance_agreement_(distance_agreement),
      n_(model.num_dofs()),
      data_(model.MakeData()) {
  M_.setZero(n_, n_);
  G_.setZero(n_);
  q_.setZero(n_);
  Mv_.setZero(n_);
  g_prev_.setZero(2 * n_);
  g_cur_.setZero(2 * n_);
  s_prev_.setZero(2 * n_);
  s_cur_.setZero(2 * n_);
}

EnergyErrorBound::~EnergyErrorBound() = default;

void EnergyErrorBound::Observe(const TraceRow& row, ContinuousDistanceBound& rates) {
  const double E = row.diag.E_A;
  if (row.q.size() != n_ || row.qdot.size() != n_ || !row.q.allFinite() ||
      !row.qdot.allFinite() || !std::isfinite(E)) {
    Reset();
    return;
  }
  // Only a period that starts above E_A,max is checked: the weights are
  // needed at its two ends alone.
  const bool checked_end = have_prev_ && E_prev_ > p_.E_A_max;
  tolerance_ = NAN;
  if (!(E > p_.E_A_max) && !checked_end) {
    Remember(row, E);
    return;
  }
  // dE/dqdot = M qdot (T = 1/2 qdot^T M qdot), each component scaled by
  // max(1, |y_i|) as the error control scales it.
  model_.SetState(row.q, row.qdot, data_.get());
  model_.CalcMassMatrix(*data_, &M_);
  Mv_.noalias() = M_ * row.qdot;
  for (int i = 0; i < n_; ++i) {
    g_cur_[n_ + i] = std::abs(Mv_[i]);
    s_cur_[i] = std::max(1.0, std::abs(row.q[i]));
    s_cur_[n_ + i] = std::max(1.0, std::abs(row.qdot[i]));
  }
  // dV_A/dq_j: alpha times d*'s rate with q_j, where V_A is not 0 (eq. 14).
  // The bound covers every pair, so a switch of the closest pair within the
  // error's reach changes nothing.
  const bool in_range = !(row.diag.d_star > p_.d0);
  if (in_range) rates.CalcDistanceRates(row.q, &G_);
  // dT/dq_j by central differences of T (smooth in q), the model's own.
  q_ = row.q;
  const auto T_at = [&](double qj, int j) {
    q_[j] = qj;
    model_.SetState(q_, row.qdot, data_.get());
    return model_.CalcKineticEnergy(*data_);
  };
  for (int j = 0; j < n_; ++j) {
    const double step = 1e-6 * std::max(1.0, std::abs(row.q[j]));
    const double T_plus = T_at(row.q[j] + step, j);
    const double T_minus = T_at(row.q[j] - step, j);
    q_[j] = row.q[j];
    const double dT = std::abs(T_plus - T_minus) / (2 * step);
    g_cur_[j] = dT + (in_range ? p_.alpha * G_[j] : 0.0);
  }
  if (checked_end && std::isfinite(row.integrator_accuracy)) {
    // I1, I2: each accepted step's local error is at most its estimate, and
    // the larger of that estimate's RMS norms over q and over qdot (n
    // components each, relative with a unit floor) is <= acc: each component
    // is within sqrt(n) acc max(1, |y_i|). I3: the period's errors add, each
    // gradient and scale the larger of the period's two ends.
    const long steps = std::max(1L, row.integrator_steps - steps_prev_);
    double sum = 0;
    for (int i = 0; i < 2 * n_; ++i)
      sum += std::max(g_prev_[i], g_cur_[i]) * std::max(s_prev_[i], s_cur_[i]);
    const double integration =
        static_cast<double>(steps) * std::sqrt(static_cast<double>(n_)) *
        row.integrator_accuracy * sum;
    // I4: E_A's own evaluation at both ends: V_A through the fast tier's d*
    // (within distance_agreement of the exact one) and T's sum of n^2 terms.
    const double eps = std::numeric_limits<double>::epsilon();
    const double evaluation = 2 * p_.alpha * distance_agreement_ +
                              4.0 * n_ * n_ * eps * (std::abs(E_prev_) + std::abs(E));
    tolerance_ = integration + evaluation;
  }
  std::swap(g_prev_, g_cur_);
  std::swap(s_prev_, s_cur_);
  Remember(row, E);
}

void EnergyErrorBound::Remember(const TraceRow& row, double E) {
  steps_prev_ = row.integrator_steps;
  E_prev_ = E;
  have_prev_ = true;
}

}  // namespace apverify::analysis
