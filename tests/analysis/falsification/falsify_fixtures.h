#pragma once
// What the falsifier's tests share: the built-in M545, a short AP+ scenario
// on it, and the shipped mutants' paths.
#include <memory>
#include <string>

#include <Eigen/Core>

#include "analysis/simulation/scenario.h"
#include "model/robot_model.h"

#ifndef APVERIFY_SCENARIO_DIR
#error "APVERIFY_SCENARIO_DIR must name the shipped scenarios"
#endif

namespace apverify::analysis::test_fixtures {

inline const model::RobotDescription& M545() {
  static const model::RobotDescription d = model::LoadRobotDescription(model::BuiltinRobotPath());
  return d;
}

// AP+ on the M545, a short horizon at 1 kHz sampled control.
inline Scenario ShortScenario(double duration) {
  Scenario s;
  s.name = "falsifier_test";
  s.model = std::make_shared<const model::RobotModel>(M545());
  s.q0 = (Eigen::VectorXd(5) << 0.0, 0.5, -0.2, 0.3, -0.6).finished();
  s.qdot0 = Eigen::VectorXd::Zero(5);
  s.controller.type = ControllerSpec::Type::kTorqueSchedule;
  s.controller.torque_schedule =
      Trajectory({0.0}, {Eigen::VectorXd::Zero(5)}, Interpolation::kConstant);
  s.method = Method::kApPlus;
  s.duration = duration;
  s.control_rate = 1000;
  s.trace_rate = 100;
  return s;
}

inline std::string MutantPath(const std::string& file) {
  return std::string(APVERIFY_SCENARIO_DIR) + "/mutants/" + file;
}

}  // namespace apverify::analysis::test_fixtures
