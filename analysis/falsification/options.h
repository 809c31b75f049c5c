#pragma once
/// @file
/// The falsifier's options: one struct, validated in one place. The command
/// line's flags (--name-with-dashes) and the configs' YAML keys
/// (name_with_underscores) are the field names; both map their values onto
/// this struct and report Validate()'s violations with the flag or the
/// file:line:col.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "analysis/simulation/scenario.h"
#include "analysis/simulation/trajectory.h"

namespace apverify::analysis {

struct Evaluation;  // robustness.h: one simulated input

/// The search algorithms: NLopt's global (crs2, isres, direct-l, mlsl with a
/// local bobyqa) and local (bobyqa, sbplx, neldermead) optimizers, and
/// uniform random search.
enum class Optimizer { kCrs2, kIsres, kDirectL, kMlsl, kBobyqa, kSbplx, kNelderMead, kRandom };
/// "crs2", "isres", "direct-l", "mlsl", "bobyqa", "sbplx", "neldermead", "random".
const char* ToString(Optimizer optimizer);
/// False (and *optimizer untouched) for an unknown name.
bool ParseOptimizer(const std::string& name, Optimizer* optimizer);
/// Every optimizer, in the order above.
const std::vector<Optimizer>& AllOptimizers();
/// "crs2, isres, ..., random": the names for messages and --help.
std::string OptimizerNames();

/// The plant the searches simulate: each scenario's own, or the fast plant
/// (eigen-rk-merson at the scenario's accuracy and max step) for all.
enum class PlantChoice { kScenario, kFast };
const char* ToString(PlantChoice plant);
bool ParsePlantChoice(const std::string& name, PlantChoice* plant);

/// Named search configurations of falsify and campaign (--preset). benchmark,
/// the default: the falsification benchmark's NLopt configuration (docs/
/// falsification.md), Nelder-Mead from one uniform sample, restarted after
/// 10 simulations, initial simplex over the whole range, 0.5 box margin, 2
/// coarse restarts, saturation weight 0.05; random: uniform random search.
/// Both search 3 linearly interpolated control points in a box of half the
/// actuator limits. Explicit flags override the preset's values.
enum class Preset { kBenchmark, kRandom };
const char* ToString(Preset preset);
bool ParsePreset(const std::string& name, Preset* preset);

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
  /// each world axis; for joint_pd every waypoint within the joint limits.
  /// The nominal controller is the scenario's, closed loop; the torque
  /// settings above are unused.
  bool search_reference{false};
  double reference_radius{0.5};          ///< [m] > 0
  /// Also search the initial state over the safe start set: q anywhere
  /// within the joint limits with d*(q) > d_end and V_A(q) < E_A,max, and
  /// qdot of any direction with E_A = T + V_A <= E_A,max (the AP+
  /// parameters of the scenario; methods ap+ and ap+switch). The torque box
  /// stays centred on the gravity forces of the scenario's q0. The start dims
  /// are [q (N), direction u in [-1, 1]^N (N), kinetic-energy share s (1)]:
  /// T = s * start_speed * (E_A,max - V_A(q)), qdot = u * sqrt(2 T / u'M u).
  bool search_start{false};
  double start_speed{1};                 ///< (0, 1]
};

/// A setting that breaks a rule: the field (as the flag and key name it),
/// its value as text, and the rule.
struct OptionViolation {
  std::string field;  ///< e.g. "effort_fraction"
  std::string value;  ///< e.g. "1.5"
  std::string rule;   ///< e.g. "must be > 0 and <= 1"
};

/// The falsifier's settings.
struct FalsifierOptions {
  SearchSpace space;
  Optimizer optimizer{Optimizer::kRandom};
  long budget{100};        ///< simulations, >= 1
  uint64_t seed{1};        ///< master seed
  int threads{1};          ///< for random search (results do not depend on it)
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
  /// (unless an init sample is better). Coarse to fine, as in FalStar's
  /// adaptive input refinement: a few dims find an extreme push quickly, the
  /// later runs shape it in time. 0 = none; ignored for K = 1.
  long coarse_restarts{0};
  /// Robustness shaping for NLopt: it minimizes rho - w * max(0, s - 1),
  /// s the largest ratio of a requested force to its actuator limit (the
  /// guarantee's feasibility assumption). Where AP+ regulates E_A, rho is a
  /// plateau and its violations are holes reached only by saturating the
  /// actuators; s slopes towards them. Violations are still rho <= 0; 0 =
  /// plain rho.
  double saturation_weight{0};
  /// Overrides of the scenario for the search (SearchScenario): the plant,
  /// and the horizon [s] (0 keeps the scenario's).
  PlantChoice plant{PlantChoice::kScenario};
  double duration{0};
  /// Called after every simulation (serial optimizers) or in index order
  /// (random search) with the count so far and the best rho; may be empty.
  std::function<void(long simulations, double best_rho)> on_progress;
  /// Called with every simulation's evaluation (a test's or a study's look
  /// at every run): the serial optimizers in order, before on_progress; the
  /// random search as each sample finishes (under a lock, in completion
  /// order with several threads, including samples beyond a violation that
  /// stopped the search). May be empty.
  std::function<void(const Evaluation&)> on_simulation;

  /// The preset the settings started from ("benchmark", "random"), recorded
  /// in the outputs; empty when they were set one by one (a config file).
  std::string preset;

  /// Every rule the settings break, each naming the field; empty if valid.
  std::vector<OptionViolation> Validate() const;
};

/// Sets `preset`'s search settings (optimizer, the NLopt settings, control
/// points, interpolation, effort fraction) and its name; the other fields
/// (budget, seed, plant, ...) are left as they are.
void ApplyPreset(Preset preset, FalsifierOptions* options);
/// FalsifierOptions{} with ApplyPreset.
FalsifierOptions PresetOptions(Preset preset);

/// The scenario as a search runs it: the plant and horizon overrides of
/// `options` applied. @throws std::invalid_argument for the fast plant on a
/// scenario with continuous control.
Scenario SearchScenario(const Scenario& scenario, const FalsifierOptions& options);

}  // namespace apverify::analysis
