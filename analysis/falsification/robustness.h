#pragma once
/// @file
/// The robustness of one closed-loop run, dense in time,
///   rho = min over t of min((V_c_hat - E_A) / V_c_hat, d* / d0),
/// rho <= 0 a violation; the one refinement of d* between control ticks
/// (the falsifier's and the certification's); and the classification of a
/// violation.

#include <cmath>
#include <memory>
#include <string>

#include <Eigen/Core>

#include "analysis/falsification/input_mapping.h"
#include "analysis/falsification/trajectory_resampler.h"
#include "analysis/simulation/scenario.h"
#include "analysis/simulation/simulator.h"
#include "model/robot_model.h"

namespace apverify::analysis {

/// The smallest d* [m] along the simulated trajectory between two ticks a
/// and b: the interval resampled (TrajectoryResampler: a's state and held
/// command re-integrated, or the Hermite interpolant of a continuous-control
/// run) at `steps` interior times, each a fast-tier distance query; never
/// larger than min(d_a, d_b), the known values at the ends. *q_min and
/// *t_min (optional) receive the configuration and time of the result; the
/// re-integration failing leaves the ends' values.
double RefineSegmentAlongTrajectory(TrajectoryResampler* resampler, const TickState& a, double d_a,
                                    const TickState& b, double d_b, bool held, int steps,
                                    Eigen::VectorXd* q_min = nullptr, double* t_min = nullptr);

/// The smallest d* of a run, dense in time: fed the ticks in order, it keeps
/// the smallest tick value and, at every local minimum of the ticks' d*
/// below d0, refines both intervals around it along the trajectory
/// (RefineSegmentAlongTrajectory, in time order). One instance per run;
/// allocates only while a refinement runs.
class RefinedDistance {
 public:
  /// `model` null: the ticks only. `d0` [m] > 0: refine below it. `held`:
  /// the command is held between the ticks (sampled control); false for a
  /// continuous-control run.
  RefinedDistance(const model::RobotModel* model, double d0, int steps = 12, bool held = true);
  ~RefinedDistance();
  /// One tick: its state, the command applied from it on, and its d*.
  void Observe(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& qdot,
               const Eigen::VectorXd& f_applied, double d_star);

  double min_distance() const { return min_; }              ///< [m], refined
  double min_distance_ticks() const { return min_ticks_; }  ///< [m], ticks only
  double time_of_min() const { return t_min_; }  ///< [s] of the smallest d* (a tick or a sample)
  const Eigen::VectorXd& q_at_min() const { return q_min_; }  ///< empty before any tick
  int refinements() const { return refinements_; }

 private:
  void Note(double d, const Eigen::VectorXd& q, double t);
  const model::RobotModel* model_;
  std::unique_ptr<TrajectoryResampler> resampler_;
  double d0_;
  int steps_;
  bool held_;
  double min_{INFINITY}, min_ticks_{INFINITY}, t_min_{0};
  Eigen::VectorXd q_min_;
  // The last two ticks before the current one.
  TickState prev2_, prev1_, cur_;
  Eigen::VectorXd q_ref_;
  double d_prev2_{INFINITY}, d_prev1_{INFINITY};
  long seen_{0};
  int refinements_{0};
};

/// The margin a violation broke: the energy bound (E_A >= V_c_hat) or the
/// distance (d* <= 0).
enum class Margin { kNone, kEnergy, kDistance };
/// "none", "energy", "distance".
const char* ToString(Margin m);
/// False (and *m untouched) for an unknown name.
bool ParseMargin(const std::string& name, Margin* m);

/// The robustness of one run, dense in time.
struct Robustness {
  double rho{INFINITY};             ///< min(energy_margin, distance_margin)
  double energy_margin{INFINITY};   ///< min over ticks of (V_c_hat - E_A) / V_c_hat
  double distance_margin{INFINITY}; ///< min of d*/d0 over ticks and refined segments
  double min_distance{INFINITY};    ///< [m], refined
  double min_distance_ticks{INFINITY};  ///< [m], at the ticks only
  double time_of_min{0};            ///< [s] of the smallest d* (a tick or a refined sample)
  Eigen::VectorXd q_at_min_distance;  ///< the critical configuration (refined)
  double max_energy{-INFINITY};     ///< [J]
  double energy_bound{NAN};         ///< V_c_hat [J]
  int refinements{0};               ///< local minima refined between ticks
  /// The violation, if rho <= 0: which margin broke first and when [s] (the
  /// first tick with E_A >= V_c_hat or d* <= 0; a d* <= 0 found only between
  /// ticks by the refinement counts at its sample's time).
  Margin broken{Margin::kNone};
  double violation_time{NAN};
  /// Ticks whose E_A (under an energy law) or d* was NaN, or d* = -inf: a
  /// numerical failure, never skipped.
  long non_finite_ticks{0};
  /// [J] The largest rise of E_A from a tick below V_c_hat to the next (an
  /// energy law's run), and the largest from such a tick at or above
  /// E_A,max whose command was delivered unsaturated: what the sampled-data
  /// precondition's per-period bounds (B2, B1) are held against. -inf where
  /// no such period was seen.
  double max_period_rise{-INFINITY};
  double max_rise_above_ceiling{-INFINITY};
};

/// Why a run violated the property, or why it is no evidence.
enum class Violation {
  kNone,          ///< rho > 0
  kGuarantee,     ///< an energy law (ap+, ap+switch) whose preconditions hold, the
                  ///< forces feasible, the run complete: a real counterexample
  kAssumption,    ///< the actuators saturated, or an end stop acted: an assumption of the
                  ///< guarantee (feasible forces, no stop force) is not met
  kPrecondition,  ///< the parameters break a precondition of the guarantee (UNSAFE warnings,
                  ///< or the sampled-data bound fails at the run's rate)
  kBaseline,      ///< a method without a guarantee (none, ap)
  kNumerical,     ///< the integrator failed or hit the wall-clock limit
  /// The run left a joint range by more than model::kJointRangeTolerance:
  /// not a run the machine can make, so no counterexample of anything
  /// (whatever its rho).
  kInvalid,
};
/// "none", "guarantee", "assumption", "precondition", "baseline",
/// "numerical", "invalid".
const char* ToString(Violation v);
/// False (and *v untouched) for an unknown name.
bool ParseViolation(const std::string& name, Violation* v);
/// The class of a run of `scenario` by the cause at its violation: invalid
/// (left a joint range, or the module faulted), none (rho > 0), numerical
/// (not completed, or a non-finite E_A or d*), baseline (no energy law),
/// precondition (parameters UNSAFE, or a start outside the safe set),
/// assumption (the actuators saturated, or an end stop acted, at or before
/// the violation time), else guarantee.
Violation Classify(const Robustness& rb, const SimulationResult& result, const Scenario& scenario,
                   bool start_in_safe_set = true);
/// Ranks violations for reporting: a real counterexample first, then
/// saturated, broken preconditions, baseline, numerical (0 to 4); 5 for
/// kInvalid and kNone, which are no violations.
int Severity(Violation v);
/// Whether the guarantee's preconditions hold for the scenario's method and
/// parameters: an energy law (ap+, ap+switch) without UNSAFE warnings, and
/// the sampled-data bound at its rate where maxima are attached
/// (sampled_data_gate.h).
bool PreconditionsHold(const Scenario& scenario);
/// The method's d0 [m] (AP's or AP+'s), the scale of the distance margin.
double MethodD0(const Scenario& scenario);
/// Whether (q0, qdot0) lies in AP+'s safe start set by its own numbers: d* >
/// d_end and E_A = T + V_A <= E_A,max (eq. 14 and sec. 2.1). True for a method
/// without an energy law (no safe set). *why (optional) says why not.
bool StartInSafeSet(const Scenario& scenario, const Eigen::VectorXd& q0,
                    const Eigen::VectorXd& qdot0, std::string* why = nullptr);

/// One simulation of a decision vector.
struct Evaluation {
  Eigen::VectorXd x;
  Robustness robustness;
  bool completed{false};
  bool saturated{false};
  double max_saturation_ratio{0};
  Eigen::VectorXd q0, qdot0;  ///< the start state simulated
  std::string failure;
  Violation classification{Violation::kNone};
  bool left_joint_range{false};
  double max_range_excursion{0};  ///< [rad or m]
  bool start_in_safe_set{true};   ///< the start (fixed or searched) is in the safe start set
  double first_saturation_time{NAN};  ///< [s]
  /// rho <= 0 in a valid run: a violation (of some class).
  bool violates() const {
    return robustness.rho <= 0 && classification != Violation::kInvalid;
  }
};

/// Runs the scenario with x's inputs (nominal controller, start state) and
/// measures its robustness, d* refined between the ticks with `refine_steps`
/// queries per segment (0: the ticks only). @throws std::invalid_argument if
/// x's start lies outside the safe start set (check StartState first).
Evaluation EvaluateInput(const Scenario& scenario, const InputMapping& mapping,
                         const Eigen::VectorXd& x, double max_wall_s = 0,
                         int refine_steps = 12);

}  // namespace apverify::analysis
