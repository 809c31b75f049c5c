#pragma once
/// @file
/// The simulated trajectory between two control ticks, resampled: the state
/// at the first tick (the integrator's own), the command the zero-order hold
/// kept over the interval, re-integrated by the fast plant's equation of
/// motion (the Simbody plant's: same model, damping and end stops) to the
/// sample times. The dense refinements of d* (the falsifier's robustness,
/// the certification's continuous-time bound) sample along it, never along a
/// straight chord in joint space (docs/distance_bound.md).

#include <memory>
#include <string>

#include <Eigen/Core>

#include "analysis/simulation/plant.h"
#include "model/robot_model.h"

namespace apverify::analysis {

/// One observed state of a run: a control tick (or an observation of a
/// continuous-control run), with the command applied from it on.
struct TickState {
  double t{0};                 ///< [s]
  Eigen::VectorXd q, qdot;
  Eigen::VectorXd f_applied;   ///< the saturated command sent to the plant at t
};

/// Re-integrates inter-tick intervals and samples them; one per thread (it
/// owns a plant and the model's working data). Allocates only when a
/// resampling needs more samples than any before.
class TrajectoryResampler {
 public:
  /// Relative accuracy of the re-integration (Merson's 4(3) pair), finer
  /// than any shipped scenario's integrator.
  static constexpr double kAccuracy = 1e-9;

  explicit TrajectoryResampler(const model::RobotModel& model);
  ~TrajectoryResampler();

  /// Samples [a.t, b.t] at a.t + i (b.t - a.t) / n, i = 1..n (column i-1 of
  /// q() and qdot(); column n-1 is the re-integrated state at b.t). `held`:
  /// a.f_applied held over the interval (sampled control), re-integrated;
  /// else (continuous control, whose command is not held) the cubic Hermite
  /// interpolant of the integrator's states (q, qdot) at both ends. Returns
  /// false (failure() says why) if the re-integration failed.
  bool Resample(const TickState& a, const TickState& b, bool held, int n);

  const Eigen::MatrixXd& q() const { return q_; }        ///< N x n
  const Eigen::MatrixXd& qdot() const { return v_; }     ///< N x n
  /// [s] of sample i (0-based: i + 1 of n).
  double time(int i) const { return t_a_ + (i + 1) * h_ / n_; }
  int num_samples() const { return n_; }
  /// Re-integrated q(b.t) - b.q, per dof (0 for the Hermite interpolant):
  /// how far the resampled trajectory lands from the recorded one.
  const Eigen::VectorXd& end_gap() const { return gap_; }
  const std::string& failure() const { return failure_; }

  /// d* by the fast tier at q (qdot zero: distances depend on q only).
  double DistanceAt(const Eigen::Ref<const Eigen::VectorXd>& q);
  /// The plant's qddot at (q, qdot) under the command f.
  void CalcAcceleration(const Eigen::VectorXd& q, const Eigen::VectorXd& qdot,
                        const Eigen::VectorXd& f, Eigen::VectorXd* qddot);

 private:
  const model::RobotModel& model_;
  std::unique_ptr<FastPlant> plant_;
  std::unique_ptr<model::ModelData> data_;
  model::Proximity prox_;
  Eigen::MatrixXd q_, v_;
  Eigen::VectorXd gap_, zero_, qs_, vs_;
  double t_a_{0}, h_{0};
  int n_{0};
  std::string failure_;
};

}  // namespace apverify::analysis
