#pragma once
/// @file
/// The search space of the falsifier as a map from a decision vector in
/// [0, 1]^dim to the inputs of one run.

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "analysis/falsification/options.h"
#include "analysis/simulation/nominal_controller.h"
#include "analysis/simulation/scenario.h"
#include "analysis/simulation/trajectory.h"
#include "model/robot_model.h"

namespace apverify::analysis {

/// The decision vector x in [0,1]^dim mapped to the inputs of one run: the
/// control points of the input (torques, or reference waypoints) and, when
/// searched, the start state. The input part comes first and is ordered
/// control point major: x[k*P + i] is coordinate i of control point k (P =
/// N torques, 3 task coordinates or N joint coordinates); the start part
/// follows.
class InputMapping {
 public:
  /// @throws std::invalid_argument for K < 1, a fraction outside (0, 1], a
  ///         radius <= 0, a scenario whose duration is not > 0, or
  ///         search_reference on a scenario without a task_pd or joint_pd
  ///         controller.
  InputMapping(const Scenario& scenario, const model::RobotModel& model,
               const SearchSpace& space);
  int dim() const { return input_dim() + start_dim(); }
  int input_dim() const { return K_ * P_; }
  int start_dim() const { return search_start_ ? 2 * N_ + 1 : 0; }
  int num_dofs() const { return N_; }
  int control_points() const { return K_; }
  int coordinates() const { return P_; }  ///< of one control point
  Interpolation interpolation() const { return interpolation_; }
  bool searches_reference() const { return search_reference_; }
  bool searches_start() const { return search_start_; }
  /// The bounds of one control point's coordinates [N m or N; m; rad or m].
  const Eigen::VectorXd& lower() const { return lower_; }
  const Eigen::VectorXd& upper() const { return upper_; }
  /// The K control-point times [s].
  const std::vector<double>& times() const { return times_; }
  /// The control points of x's input part (K vectors of size P), its
  /// coordinates clamped into [0, 1] first. @throws std::invalid_argument
  /// for a wrong size.
  std::vector<Eigen::VectorXd> ControlPoints(const Eigen::VectorXd& x) const;
  /// The trajectory of x's input: f_o(t), or the reference.
  Trajectory Schedule(const Eigen::VectorXd& x) const;
  /// The nominal controller of x: the torque schedule, or the scenario's
  /// controller tracking x's reference.
  std::unique_ptr<NominalController> MakeController(const Eigen::VectorXd& x) const;
  /// Whether every control point of `points` lies within the bounds (plus
  /// `tol` times the box's width).
  bool WithinBounds(const std::vector<Eigen::VectorXd>& points, double tol = 1e-9) const;
  /// The start state of x (the scenario's own unless the start is searched)
  /// into *q0, *qdot0. Returns how far it lies outside the safe start set:
  /// 0 inside, else (d_end - d*)/d0 plus (V_A - E_A,max)/E_A,max for the
  /// rules it breaks (*why names them). `data` belongs to `model`, the
  /// scenario's robot.
  double StartState(const Eigen::VectorXd& x, const model::RobotModel& model,
                    model::ModelData* data, Eigen::VectorXd* q0, Eigen::VectorXd* qdot0,
                    std::string* why = nullptr) const;

 private:
  void CheckSize(const Eigen::VectorXd& x) const;  ///< @throws std::invalid_argument
  int K_{0}, N_{0}, P_{0};
  Interpolation interpolation_;
  bool search_reference_{false}, search_start_{false};
  ControllerSpec controller_;  // the scenario's (reference mode)
  Eigen::VectorXd lower_, upper_;
  std::vector<double> times_;
  Eigen::VectorXd q0_, qdot0_, q_lower_, q_upper_;
  double start_speed_{1}, d0_{0}, d_end_{0}, alpha_{0}, E_A_max_{0};
};

}  // namespace apverify::analysis
