#pragma once
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "analysis/simulation/nominal_controller.h"
#include "analysis/safety/safety_module.h"
#include "analysis/simulation/scenario.h"

namespace apverify::analysis {

/// One row of a simulation trace.
struct TraceRow {
  double t{0};                   ///< [s]
  Eigen::VectorXd q, qdot;       ///< state
  Eigen::VectorXd f_o;           ///< nominal command
  Eigen::VectorXd f;             ///< the safety module's command, before saturation
  Eigen::VectorXd f_applied;     ///< what the actuators delivered (saturated f)
  SafetyDiagnostics diag;        ///< d*, energies, lambdas, zone (paper eqs. 14-28)
  double tracking_error{NAN};    ///< |p - p_ref| of the tracked point [m], if any
  Eigen::Vector3d p_tracked{Eigen::Vector3d::Constant(NAN)};  ///< world [m]
  Eigen::Vector3d p_ref{Eigen::Vector3d::Constant(NAN)};
  /// How far q lies beyond the joint ranges (an end stop engaged) [rad or m].
  double range_excursion{0};
  /// |f - f(f_o := g)| where the energy law cuts the nominal command, with
  /// SimulationOptions::probe_nominal (ControlLoop::ProbeNominal); NaN else.
  double nominal_influence{NAN};
  /// Steps the plant's integrator had taken from the start up to this tick.
  long integrator_steps{0};
  /// The accuracy its error control keeps per step (a relative error with a
  /// unit floor) at states on the ticks; NaN for an integrator without error
  /// control (eigen-rk4) and under continuous control (interpolated states).
  double integrator_accuracy{NAN};
};

/// What a closed-loop simulation showed.
struct SimulationResult {
  bool completed{false};         ///< reached the end time
  std::string failure;           ///< why not (integrator failure), else empty
  bool collided{false};          ///< d* <= 0 at some control tick
  double min_distance{INFINITY};  ///< smallest d* seen at the ticks [m]
  double time_of_min_distance{0};
  Eigen::VectorXd q_at_min_distance;  ///< configuration at the smallest d*
  double max_energy{-INFINITY};  ///< largest E_A seen [J]
  double energy_bound{NAN};      ///< V_c_hat of the method [J]
  bool energy_bound_exceeded{false};  ///< E_A >= V_c_hat at some tick
  /// The guarantee assumes feasible forces: a saturated run is reported as
  /// "assumption not met", never hidden.
  bool saturated{false};
  long saturated_ticks{0};
  double first_saturation_time{NAN};  ///< [s] of the first saturated tick, NaN if none
  double max_saturation_ratio{0};  ///< max over ticks and joints of |f_i| / effort_i
  /// The end stops: ticks at which a joint was beyond its range, the first
  /// such time, and the largest overshoot [rad or m] with its dof and time.
  long stop_ticks{0};
  double first_stop_time{NAN};
  double max_range_excursion{0};
  int range_excursion_dof{-1};
  double time_of_max_range_excursion{NAN};
  /// The run left a joint range by more than model::kJointRangeTolerance: not
  /// a run the machine can make, evidence of nothing.
  bool left_joint_range{false};
  /// The safety module saw a non-finite input and commanded its safe command;
  /// the run stopped there (not completed) and is no evidence: invalid.
  bool module_fault{false};
  double max_tracking_error{NAN};  ///< [m], if the controller tracks a point
  double final_tracking_error{NAN};
  double sim_time_s{0};
  double wall_time_s{0};
  long ticks{0};
  /// The plant integrator's work: steps taken and attempted (rejected ones
  /// included) and evaluations of the equation of motion (Simbody's
  /// realizations for the Simbody plant).
  long integrator_steps{0}, integrator_attempts{0}, dynamics_evaluations{0};
  std::vector<TraceRow> trace;
};

/// Options of one run beyond the scenario.
struct SimulationOptions {
  bool record_trace{true};
  /// Replaces the scenario's nominal controller (a falsifier's input).
  const NominalController* controller{nullptr};
  /// Replace the scenario's initial state (a falsifier's start); size N.
  const Eigen::VectorXd* q0{nullptr};
  const Eigen::VectorXd* qdot0{nullptr};
  /// Called after every control tick with the row of that tick (for
  /// monitoring); may be empty.
  std::function<void(const TraceRow&)> on_tick;
  /// Stops a run that takes longer than this on the wall clock [s] (0: no
  /// limit), reported as a numerical failure: an adaptive integrator can
  /// crawl where the continuous law slides along one of its switching
  /// surfaces (d* = d0, a change of the closest pair).
  double max_wall_s{0};
  /// Re-evaluate the module without the nominal command where the energy law
  /// cuts it (TraceRow::nominal_influence): the certification's check of the
  /// command sent.
  bool probe_nominal{false};
};

/// Runs the scenario's closed loop: the nominal controller and the safety
/// module are sampled at the control rate with a zero-order hold (or
/// evaluated continuously inside the dynamics if control_rate == 0), the
/// actuators saturate at their effort limits, and the plant is integrated to
/// the scenario's accuracy. The plant is Simbody's (the reference) unless the
/// integrator type is eigen-rk-merson or eigen-rk4: then it is the fast plant
/// of analysis/plant.h, same model, sampled control only. An integrator
/// failure is reported, not thrown.
/// @throws std::invalid_argument for an invalid scenario (sizes, method, a
/// fast plant with continuous control).
SimulationResult Simulate(const Scenario& scenario, const SimulationOptions& options = {});

/// The share of ticks on which the module may ask for more than the
/// actuators deliver before `simulate` warns (any saturated tick already
/// marks the guarantee's assumption as not met).
constexpr double kSaturationTolerance = 0.01;
/// Whether more than kSaturationTolerance of the run's ticks saturated.
inline bool SaturationBeyondTolerance(const SimulationResult& r) {
  return r.ticks > 0 && r.saturated_ticks > kSaturationTolerance * r.ticks;
}

/// Writes a trace as CSV: time, q, qdot, f_o, f, f_applied, d*, E_A, V_A, T,
/// zone and the lambdas, one row per trace sample.
std::string TraceToCsv(const std::vector<std::string>& dof_names, const std::vector<TraceRow>& trace);

}  // namespace apverify::analysis
