#pragma once
/// @file
/// A simulation-based falsifier of the collision-avoidance guarantee: it
/// searches open-loop nominal torque schedules (the input f_o of the safety
/// module) for one that drives the closed loop to a violation of
///   rho = min over t of min((V_c_hat - E_A) / V_c_hat, d* / d0) > 0,
/// with NLopt's global and local optimizers or uniform random search.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "analysis/safety_params.h"
#include "analysis/scenario.h"
#include "analysis/simulator.h"
#include "analysis/trajectory.h"
#include "model/robot_model.h"

namespace apverify::analysis {

/// SplitMix64's output function of `x` (the state after one increment).
uint64_t SplitMix64(uint64_t x);
/// The seed of sample or restart `index` of a run with master seed `master`:
/// SplitMix64(SplitMix64(master) ^ index). Hashing the master first keeps
/// neighbouring masters from sharing samples (with master ^ index, master 5's
/// sample 1 would be master 4's sample 0).
uint64_t DeriveSeed(uint64_t master, uint64_t index);

/// The search space: a torque schedule for every dof from K control points
/// spread evenly over [0, duration], each dof bounded by
/// center_i +- effort_fraction * effort_i (and always within +-effort_i).
struct SearchSpace {
  int control_points{4};                 ///< K >= 1
  Interpolation interpolation{Interpolation::kLinear};
  double effort_fraction{0.5};           ///< (0, 1] of the actuator limits
  /// True centres the box on the gravity-holding forces g(q0) of the initial
  /// posture (clamped into the limits), false on zero.
  bool center_on_gravity{true};
};

/// The decision vector x in [0,1]^(K*N) mapped to torques: the bounds and
/// the schedule. x is ordered control point major: x[k*N + i] is dof i at
/// control point k.
class TorqueMapping {
 public:
  /// @throws std::invalid_argument for K < 1, a fraction outside (0, 1] or a
  ///         scenario whose duration is not > 0.
  TorqueMapping(const Scenario& scenario, const model::RobotModel& model,
                const SearchSpace& space);
  int dim() const { return K_ * N_; }
  int num_dofs() const { return N_; }
  int control_points() const { return K_; }
  const Eigen::VectorXd& lower() const { return lower_; }  ///< per dof [N m or N]
  const Eigen::VectorXd& upper() const { return upper_; }
  /// The K control-point times [s].
  const std::vector<double>& times() const { return times_; }
  /// The torques of the control points (K vectors of size N); x is clamped
  /// into [0, 1] first. @throws std::invalid_argument for a wrong size.
  std::vector<Eigen::VectorXd> ControlPoints(const Eigen::VectorXd& x) const;
  /// The schedule f_o(t) of x.
  Trajectory Schedule(const Eigen::VectorXd& x) const;
  /// Whether every control point of `points` lies within the bounds (plus
  /// `tol` times the box's width).
  bool WithinBounds(const std::vector<Eigen::VectorXd>& points, double tol = 1e-9) const;

 private:
  int K_{0}, N_{0};
  Interpolation interpolation_;
  Eigen::VectorXd lower_, upper_;
  std::vector<double> times_;
};

/// The smallest d* [m] on the straight segment q_a -> q_b in configuration
/// space, by golden-section search over the segment parameter (d* there
/// assumed unimodal), `steps` fast-tier distance queries; never larger than
/// min(d_a, d_b), the known values at the ends. *q_min (optional) receives
/// the configuration of the result.
double RefineSegmentMinDistance(const model::RobotModel& model, model::ModelData* data,
                                const Eigen::VectorXd& q_a, double d_a,
                                const Eigen::VectorXd& q_b, double d_b, int steps,
                                Eigen::VectorXd* q_min = nullptr);

/// The robustness of one run, dense in time.
struct Robustness {
  double rho{INFINITY};             ///< min(energy_margin, distance_margin)
  double energy_margin{INFINITY};   ///< min over ticks of (V_c_hat - E_A) / V_c_hat
  double distance_margin{INFINITY}; ///< min of d*/d0 over ticks and refined segments
  double min_distance{INFINITY};    ///< [m], refined
  double min_distance_ticks{INFINITY};  ///< [m], at the ticks only
  double time_of_min{0};            ///< [s] of the tick nearest the smallest d*
  Eigen::VectorXd q_at_min_distance;  ///< the critical configuration (refined)
  double max_energy{-INFINITY};     ///< [J]
  double energy_bound{NAN};         ///< V_c_hat [J]
  int refinements{0};               ///< local minima refined between ticks
};

/// Why a run with rho <= 0 violated the property: "guarantee" (the run
/// completed without saturation: a real counterexample), "assumption" (the
/// actuators saturated: the guarantee's feasibility assumption is not met),
/// "numerical" (the integrator failed or hit the wall-clock limit); "none"
/// for rho > 0.
std::string Classify(double rho, const SimulationResult& result);

/// One simulation of a decision vector.
struct Evaluation {
  Eigen::VectorXd x;
  Robustness robustness;
  bool completed{false};
  bool saturated{false};
  double max_saturation_ratio{0};
  std::string failure;
  std::string classification{"none"};
};

/// Runs the scenario with the schedule of x as its nominal controller and
/// measures its robustness. `refine_model` (the scenario's robot, owned by
/// the calling thread) enables the dense-time refinement of d*; null skips
/// it. The scenario's record_trace is off.
Evaluation EvaluateInput(const Scenario& scenario, const TorqueMapping& mapping,
                         const Eigen::VectorXd& x, const model::RobotModel* refine_model,
                         double max_wall_s = 0, int refine_steps = 12);

/// The falsifier's settings.
struct FalsifierOptions {
  SearchSpace space;
  /// crs2 | isres | direct-l | mlsl (G_MLSL_LDS with local bobyqa) | bobyqa |
  /// sbplx | neldermead | random.
  std::string optimizer{"random"};
  long budget{100};        ///< simulations, >= 1
  uint64_t seed{1};        ///< master seed
  int threads{1};          ///< for "random" (results do not depend on it)
  double max_wall_s{60};   ///< per simulation [s]; 0 = none
  int refine_steps{12};    ///< golden-section steps per refined segment
  /// False stops at the first violation; true spends the whole budget
  /// searching for the smallest rho (the worst violation).
  bool keep_going{false};
  /// Uniform samples evaluated before each NLopt optimizer run (restart),
  /// which then starts from the best of them; 0: every run starts from one
  /// uniform point. They are the samples random search draws, in the same
  /// order, and count in the budget and in the Clopper-Pearson bound.
  long init_samples{0};
  /// Simulations of one NLopt optimizer run before it is restarted (fresh
  /// uniform samples, a new start); 0: run until it converges.
  long restart_after{0};
  /// The NLopt local optimizers' initial step, a fraction of each
  /// coordinate's [0, 1] range; 0: NLopt's own choice.
  double initial_step{0};
  /// Called after every simulation (serial optimizers) or in index order
  /// (random search) with the count so far and the best rho; may be empty.
  std::function<void(long simulations, double best_rho)> on_progress;
};
/// The optimizer names FalsifierOptions::optimizer accepts.
const std::vector<std::string>& FalsifierOptimizers();

/// What a falsification run found.
struct FalsifierResult {
  bool falsified{false};
  long simulations{0};
  Evaluation best;               ///< the smallest rho seen (the violation if falsified)
  long best_index{-1};           ///< its simulation index (0-based)
  /// Simulations up to and including the first violation (-1 if none): the
  /// benchmark's "simulations to falsify", also with keep_going.
  long first_violation_simulations{-1};
  long violations{0};            ///< runs with rho <= 0
  std::string classification{"none"};
  long numerical_failures{0};    ///< runs that did not complete
  long uniform_samples{0};       ///< uniformly sampled runs (for the bound)
  long uniform_violations{0};
  /// Uniform samples that did not complete (integrator failure, wall-clock
  /// limit) without a violation before they stopped: nothing is known of
  /// their end, so the bound counts them as violations (conservative).
  long uniform_incomplete{0};
  /// Clopper-Pearson 95% upper bound on the violation probability of a
  /// uniform input, from the uniform samples (NaN if there were none, or if
  /// the search stopped at a violation, which biases the count).
  double violation_probability_upper{NAN};
  std::vector<uint64_t> restart_seeds;  ///< the seed of each optimizer run
};

/// Searches for an input with rho <= 0, stopping at the first one or after
/// the budget. @throws std::invalid_argument for an unknown optimizer or a
/// budget < 1 (the message names the option and its value).
FalsifierResult Falsify(const Scenario& scenario, const FalsifierOptions& options);

/// The one-sided Clopper-Pearson upper confidence bound of a binomial
/// probability after k successes in n trials, at confidence 1 - alpha: the
/// p with P[Bin(n, p) <= k] = alpha (1 for k >= n). For k = 0 it is
/// 1 - alpha^(1/n). @throws std::invalid_argument for n < 1, k < 0, alpha
/// outside (0, 1).
double ClopperPearsonUpper(long n, long k, double alpha = 0.05);

/// A violation, with everything needed to replay it.
struct Counterexample {
  std::string scenario_path;
  std::string scenario_name;
  std::string method;
  SafetyParams params;                      ///< of the method, as simulated
  double duration{0};
  double control_rate{0};
  double integrator_accuracy{0};
  std::string optimizer;
  uint64_t seed{0};
  long budget{0};
  long simulation_index{-1};
  std::string version;
  SearchSpace space;
  Eigen::VectorXd x;
  std::vector<double> times;                ///< control-point times [s]
  std::vector<Eigen::VectorXd> torques;     ///< control points [N m or N]
  Eigen::VectorXd lower, upper;             ///< the bounds of the dofs
  double expected_rho{NAN};
  double energy_margin{NAN}, distance_margin{NAN};
  std::string classification;
};

/// The counterexample of a result's best run (version left empty: the
/// caller's reports::VersionString()).
Counterexample MakeCounterexample(const Scenario& scenario, const FalsifierOptions& options,
                                  const FalsifierResult& result);

}  // namespace apverify::analysis
