#pragma once
/// @file
/// The dissipation invariant's tolerance, derived from the integrator's
/// error instead of a constant (docs/certification.md, "The dissipation
/// tolerance"; assumptions I1-I4 there).
///
/// While E_A > E_A,max the law makes E_A non-increasing along the exact
/// trajectory from any state (assumption S4 of docs/sampled_data.md, what the
/// invariant checks). A simulated period starts from the integrator's state
/// at a tick and ends at its state one period later, which differs from the
/// exact flow's by the local errors of the period's steps. So the rise the
/// check can see without any fault of the law is what those errors do to
/// E_A = T + V_A (eq. 14):
///
///   |dE| <= s sqrt(n) acc sum_i |dE/dy_i| max(1, |y_i|)  +  round-off,
///
/// s the steps of the period, acc the integrator's accuracy, y = (q, qdot),
/// dE/dqdot = M qdot, dE/dq_j = dT/dq_j + dV_A/dq_j with |dV_A/dq_j| <=
/// alpha G_j (ContinuousDistanceBound::CalcDistanceRates), each |dE/dy_i|
/// and each max(1, |y_i|) the larger of the period's two ends.

#include <memory>

#include <Eigen/Core>

#include "analysis/certification/distance_bound.h"
#include "analysis/safety/safety_params.h"
#include "analysis/simulation/simulator.h"
#include "model/robot_model.h"

namespace apverify::analysis {

/// Per tick, the energy's sensitivity to the state; per period, the
/// tolerance. Allocates nothing after construction.
class EnergyErrorBound {
 public:
  /// `distance_agreement`: how far the fast tier's d* may be from the exact
  /// one (InvariantTolerances), the error of V_A's evaluation at each end.
  EnergyErrorBound(const model::RobotModel& model, const ApPlusParams& params,
                   double distance_agreement);
  ~EnergyErrorBound();

  /// |dE/dy_i| and max(1, |y_i|) at the row's state (2n each: q's, then
  /// qdot's), where a checked period starts or ends there; `rates` gives G.
  void Observe(const TraceRow& row, ContinuousDistanceBound& rates);
  /// The tolerance [J] of the rise from the previous observed tick to the
  /// current one: NaN without a previous tick, or where the integrator has
  /// no error control to derive it from (row.integrator_accuracy NaN: eigen-rk4,
  /// or continuous control, whose observations are interpolated states).
  double PeriodTolerance() const { return tolerance_; }
  /// Forget the previous tick (the next one starts a new period chain).
  void Reset() { have_prev_ = false; tolerance_ = NAN; }

 private:
  void Remember(const TraceRow& row, double E);  // the tick as the next period's start

  const model::RobotModel& model_;
  ApPlusParams p_;
  double distance_agreement_;
  int n_;
  std::unique_ptr<model::ModelData> data_;
  Eigen::MatrixXd M_;
  Eigen::VectorXd G_, q_, Mv_;
  Eigen::VectorXd g_prev_, g_cur_, s_prev_, s_cur_;  // |dE/dy_i|, max(1, |y_i|)
  long steps_prev_{0};
  double E_prev_{0};
  bool have_prev_{false};
  double tolerance_{NAN};
};

}  // namespace apverify::analysis
