#pragma once
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "analysis/simulation/nominal_controller.h"
#include "analysis/bounds/sampled_data.h"
#include "analysis/safety/safety_params.h"
#include "model/description.h"
#include "model/robot_model.h"
#include "model/robot_source.h"

namespace apverify::analysis {

/// Bounds of a run's timing, checked wherever a duration or rate is read (a
/// scenario, a certification config, a counterexample): a simulation's
/// length and its tick count stay bounded.
constexpr double kMaxDurationS = 3600;     ///< [s] the longest simulated run
constexpr double kMaxControlRateHz = 1e5;  ///< [Hz] the fastest sampled control
constexpr double kMaxTraceRows = 1e6;      ///< duration * trace_rate at most

/// The nominal controller of a scenario.
struct ControllerSpec {
  enum class Type { kTaskPd, kJointPd, kTorqueSchedule };
  Type type{Type::kTaskPd};
  TaskPdParams task_pd;
  JointPdParams joint_pd;
  Trajectory torque_schedule;
};
const char* ToString(ControllerSpec::Type type);

/// The plant's integrator. The Simbody plant (the reference): rk-merson,
/// rk3, rk2, verlet, explicit-euler, cpodes. The fast plant
/// (analysis/simulation/plant.h, the project's own dynamics, sampled control
/// only): eigen-rk-merson, eigen-rk4.
enum class IntegratorType {
  kRkMerson, kRk3, kRk2, kVerlet, kExplicitEuler, kCpodes, kEigenRkMerson, kEigenRk4
};
/// "rk-merson", ..., "eigen-rk4" (the scenario files' spelling).
const char* ToString(IntegratorType type);
/// False (and *type untouched) for an unknown name.
bool ParseIntegratorType(const std::string& name, IntegratorType* type);
/// Every name ParseIntegratorType accepts, comma separated.
std::string IntegratorTypeNames();
/// Whether the type runs on the fast plant.
bool IsFastPlant(IntegratorType type);

/// Numerical integration of the plant.
struct IntegratorSpec {
  IntegratorType type{IntegratorType::kRkMerson};
  double accuracy{1e-6};          ///< relative accuracy
  double max_step{0};             ///< [s]; 0 = the integrator's choice
};

/// One closed-loop simulation: the robot, its start, the nominal controller,
/// the safety method and its parameters, and how to simulate it.
struct Scenario {
  std::string name;
  std::string source;                 ///< file it was read from
  /// The robot, built once at load and shared by every copy of the scenario
  /// (and every run and thread); the built-in M545 by default. Its effort
  /// limits include actuator_scale.
  std::shared_ptr<const model::RobotModel> model;
  std::string robot_path;             ///< file of the robot description (robot_source.path)
  model::RobotSource robot_source;    ///< what the scenario's robot: key loads
  /// The robot's description (the model's).
  const model::RobotDescription& robot() const { return model->description(); }
  Eigen::VectorXd q0, qdot0;          ///< initial state, size N
  ControllerSpec controller;
  Method method{Method::kApPlus};
  SafetyParams params;
  double duration{10};       ///< [s] in (0, kMaxDurationS]
  /// [Hz] in [1/duration, kMaxControlRateHz]; 0 = evaluated continuously
  double control_rate{1000};
  IntegratorSpec integrator;
  double trace_rate{100};    ///< [Hz] > 0: rows of the trace per second
  /// > 0: every joint's effort limit in `model` is this times the
  /// description file's (1 = as described; < 1 weakens the actuators).
  double actuator_scale{1};
  std::vector<ParamWarning> warnings;  ///< e.g. E_A,max >= V_c_hat (unsafe by design)
  /// Where the method's parameters came from (the scenario's method block,
  /// Table 1 for the built-in M545, a --params file): DescribeParamsSource.
  std::string params_source;
  /// The model's sampled-data maxima at the parameters' V_c_hat, where a
  /// command attached them (analysis/falsification/sampled_data_gate.h): a
  /// run at a rate where the sampled-data bound fails is outside the
  /// guarantee's preconditions. Null: not judged.
  std::shared_ptr<const SampledDataMaxima> sampled_data;
};

/// Reads and validates a scenario (YAML). Every problem of the file, and of
/// the robot description it names, is reported at once, each naming
/// file:line:column, the key, the value and the rule.
/// @throws model::InputError listing every problem.
Scenario LoadScenario(const std::string& path);
Scenario ParseScenario(const std::string& path, const std::string& text);

/// Switches `scenario` to another safety law (simulate --method / --params).
/// The law's parameters come from `params_file`, a YAML file with a `method:`
/// block as in a scenario (`method_name` may then be empty: the block's law),
/// else from the scenario itself if it runs a law of the same parameters (ap+
/// and ap+switch share theirs), else, for the built-in M545 only, from
/// Table 1. For any other robot a law without parameters is an error naming
/// the keys to give. Sets method, params, warnings and params_source.
/// @throws model::InputError naming the file, key, value and rule.
void SwitchMethod(Scenario* scenario, const std::string& method_name,
                  const std::string& params_file);

}  // namespace apverify::analysis
