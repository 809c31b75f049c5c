#pragma once
/// @file
/// A simulation-based falsifier of the collision-avoidance guarantee: it
/// searches open-loop nominal torque schedules (the input f_o of the safety
/// module) for one that drives the closed loop to a violation of
///   rho = min over t of min((V_c_hat - E_A) / V_c_hat, d* / d0) > 0,
/// with NLopt's global and local optimizers or uniform random search.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "analysis/simulation/nominal_controller.h"
#include "analysis/safety/safety_params.h"
#include "analysis/simulation/scenario.h"
#include "analysis/simulation/simulator.h"
#include "analysis/simulation/trajectory.h"
#include "model/robot_model.h"

namespace apverify::analysis {

/// SplitMix64's output function of `x` (the state after one increment).
uint64_t SplitMix64(uint64_t x);
/// The seed of sample or restart `index` of a run with master seed `master`:
/// SplitMix64(SplitMix64(master) ^ index). Hashing the master first keeps
/// neighbouring masters from sharing samples (with master ^ index, master 5's
/// sample 1 would be master 4's sample 0).
uint64_t DeriveSeed(uint64_t master, uint64_t index);

/// The search space. By default the input is an open-loop torque schedule
/// for every dof from K control points spread evenly over [0, duration],
/// each dof bounded by center_i +- effort_fraction * effort_i (and always
/// within +-effort_i). With search_reference the input is instead the
/// reference of the scenario's own closed-loop controller; with
/// search_start the initial state is searched too.
struct SearchSpace {
  int control_points{4};                 ///< K >= 1
  Interpolation interpolation{Interpolation::kLinear};
  double effort_fraction{0.5};           ///< (0, 1] of the actuator limits
  /// True centres the box on the gravity-holding forces g(q0) of the initial
  /// posture (clamped into the limits), false on zero.
  bool center_on_gravity{true};
  /// Search the waypoints of the scenario's reference (its times and
  /// interpolation kept): for task_pd every waypoint anywhere in the box
  /// spanned by the scenario's waypoints, widened by reference_radius [m] on
  /// each world axis; for joint_pd every waypoint within the joint limits. The nominal controller is the
  /// scenario's, closed loop; the torque settings above are unused.
  bool search_reference{false};
  double reference_radius{0.5};          ///< [m] > 0
  /// Also search the initial state over the safe start set: q anywhere
  /// within the joint limits with d*(q) > d_end and V_A(q) < E_A,max, and
  /// qdot of any direction with E_A = T + V_A <= E_A,max (the AP+
  /// parameters of the scenario; methods ap+ and ap+switch). The torque box
  /// stays centred on the gravity forces of the scenario's q0. The start dims are
  /// [q (N), direction u in [-1, 1]^N (N), kinetic-energy share s (1)]:
  /// T = s * start_speed * (E_A,max - V_A(q)), qdot = u * sqrt(2 T / u'M u).
  bool search_start{false};
  double start_speed{1};                 ///< (0, 1]
};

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
  Eigen::VectorXd q0, qdot0;  ///< the start state simulated
  std::string failure;
  std::string classification{"none"};
};

/// Runs the scenario with x's inputs (nominal controller, start state) and
/// measures its robustness. `refine_model` (the scenario's robot, owned by
/// the calling thread) enables the dense-time refinement of d*; null skips
/// it. The scenario's record_trace is off. @throws std::invalid_argument if
/// x's start lies outside the safe start set (check StartState first).
Evaluation EvaluateInput(const Scenario& scenario, const InputMapping& mapping,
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
  /// NLopt searches [-m, 1 + m]^n and every coordinate is clamped into
  /// [0, 1] before it is simulated, so each face of the torque box (the
  /// actuator's extreme, a bang-bang input) is an open region the optimizer
  /// can land in rather than a point it creeps towards; 0 = the box itself.
  /// Random search always samples [0, 1]^n uniformly.
  double box_margin{0};
  /// The first NLopt runs (restarts) that search only the constant inputs
  /// (every control point equal: one control point's coordinates, plus the
  /// start dims), from a uniform point of that subspace; the later runs
  /// search the whole space, the first of them from the coarse runs' best
  /// (unless an init sample is better). Coarse to fine, as in FalStar's adaptive input
  /// refinement: a few dims find an extreme push quickly, the later runs
  /// shape it in time. 0 = none; ignored for K = 1.
  long coarse_restarts{0};
  /// Robustness shaping for NLopt: it minimizes rho - w * max(0, s - 1),
  /// s the largest ratio of a requested force to its actuator limit (the
  /// guarantee's feasibility assumption, eq. 29's premise). Where AP+
  /// regulates E_A, rho is a plateau and its violations are holes reached
  /// only by saturating the actuators; s slopes towards them. Violations are
  /// still rho <= 0; 0 = plain rho.
  double saturation_weight{0};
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
  /// Decision vectors whose start lay outside the safe start set: not
  /// simulated, not counted in `simulations` (search_start only).
  long rejected_starts{0};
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
  std::string integrator_type;              ///< the plant it was found on
  std::string optimizer;
  uint64_t seed{0};
  long budget{0};
  long simulation_index{-1};
  std::string version;
  SearchSpace space;
  Eigen::VectorXd x;
  std::vector<double> times;                ///< control-point times [s]
  /// The input's control points: torques [N m or N], or reference waypoints
  /// ([m] task, [rad or m] joint) with search_space.search_reference.
  std::vector<Eigen::VectorXd> torques;
  Eigen::VectorXd lower, upper;             ///< the bounds of a control point
  Eigen::VectorXd q0, qdot0;                ///< the start state simulated
  double expected_rho{NAN};
  double energy_margin{NAN}, distance_margin{NAN};
  std::string classification;
};

/// The counterexample of a result's best run (version left empty: the
/// caller's reports::VersionString()).
Counterexample MakeCounterexample(const Scenario& scenario, const FalsifierOptions& options,
                                  const FalsifierResult& result);

}  // namespace apverify::analysis
