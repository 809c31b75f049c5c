#pragma once
#include <string>
#include <vector>

#include <Eigen/Core>

#include "analysis/nominal_controller.h"
#include "analysis/safety_params.h"
#include "model/description.h"

namespace apverify::analysis {

/// The nominal controller of a scenario.
struct ControllerSpec {
  enum class Type { kTaskPd, kJointPd, kTorqueSchedule };
  Type type{Type::kTaskPd};
  TaskPdParams task_pd;
  JointPdParams joint_pd;
  Trajectory torque_schedule;
};
const char* ToString(ControllerSpec::Type type);

/// Numerical integration of the plant.
struct IntegratorSpec {
  /// Simbody plant (the reference): rk-merson | rk3 | rk2 | verlet |
  /// explicit-euler | cpodes. Fast plant (analysis/plant.h, the project's own
  /// dynamics, sampled control only): eigen-rk-merson | eigen-rk4.
  std::string type{"rk-merson"};
  double accuracy{1e-6};          ///< relative accuracy
  double max_step{0};             ///< [s]; 0 = the integrator's choice
};

/// One closed-loop simulation: the robot, its start, the nominal controller,
/// the safety method and its parameters, and how to simulate it.
struct Scenario {
  std::string name;
  std::string source;                 ///< file it was read from
  model::RobotDescription robot;      ///< loaded (the built-in M545 by default)
  std::string robot_path;             ///< file of the robot description
  Eigen::VectorXd q0, qdot0;          ///< initial state, size N
  ControllerSpec controller;
  Method method{Method::kApPlus};
  SafetyParams params;
  double duration{10};       ///< [s] > 0
  double control_rate{1000}; ///< [Hz] > 0; 0 = evaluated continuously
  IntegratorSpec integrator;
  double trace_rate{100};    ///< [Hz] > 0: rows of the trace per second
  /// > 0: every joint's effort limit in `robot` is this times the
  /// description's (1 = as described; < 1 weakens the actuators).
  double actuator_scale{1};
  std::vector<std::string> warnings;  ///< e.g. E_A,max >= V_c_hat (unsafe by design)
};

/// Reads and validates a scenario (YAML). Every problem of the file, and of
/// the robot description it names, is reported at once, each naming
/// file:line:column, the key, the value and the rule.
/// @throws model::InputError listing every problem.
Scenario LoadScenario(const std::string& path);
Scenario ParseScenario(const std::string& path, const std::string& text);

}  // namespace apverify::analysis
