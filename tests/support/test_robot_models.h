#pragma once
// The models the kinematics, dynamics and enclosure suites hold their terms
// to, built by name: "m545" (built in), "tree" (test_robots.h), "arm" (the
// URDF arm with a continuous joint, tests/data/urdf) and "ur5" (the public
// description under APVERIFY_SHARED_ROBOTS_DIR; nullptr where it is absent).
// Needs APVERIFY_TEST_DATA_DIR and APVERIFY_SHARED_ROBOTS_DIR.
#include <filesystem>
#include <memory>
#include <string>

#include "model/robot_model.h"
#include "model/robot_source.h"
#include "tests/support/test_robots.h"

namespace apverify::test {

inline std::unique_ptr<model::RobotModel> LoadTestRobot(const std::string& which) {
  if (which == "m545")
    return std::make_unique<model::RobotModel>(
        model::LoadRobotDescription(model::BuiltinRobotPath()));
  if (which == "tree")
    return std::make_unique<model::RobotModel>(model::ParseRobotDescription("tree.yaml", kTree));
  model::RobotSource s;
  s.use_ros_package_path = false;
  if (which == "arm") {
    s.path = std::string(APVERIFY_TEST_DATA_DIR) + "/urdf/arm.urdf";
    s.package_paths = {std::string(APVERIFY_TEST_DATA_DIR) + "/urdf/arm_pkg"};
  } else {
    const std::string robots = APVERIFY_SHARED_ROBOTS_DIR;
    const std::string ur = robots + "/example-robot-data/robots/ur_description";
    if (!std::filesystem::is_directory(ur)) return nullptr;
    s.path = ur + "/urdf/ur5_robot.urdf";
    s.srdf = ur + "/srdf/ur5.srdf";
    s.package_paths = {robots};
  }
  return std::make_unique<model::RobotModel>(model::LoadRobot(s));
}

}  // namespace apverify::test
