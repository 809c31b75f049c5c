// The strict scenario loader: a valid scenario loads with its values, every
// rule broken gives a message naming file:line, key, value and rule (all at
// once), the robot description's own errors are reported, and the shipped
// scenarios load.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "analysis/simulation/scenario.h"
#include "model/description.h"
#include "model/yaml_reader.h"

#ifndef APVERIFY_SCENARIO_DIR
#error "APVERIFY_SCENARIO_DIR must name the folder of the shipped scenarios"
#endif

namespace apverify::analysis {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

// A task-space scenario that sets every key.
const char* kTaskPd = R"(name: example
robot: builtin
duration: 8
control_rate: 1000
trace_rate: 50
integrator: {type: rk3, accuracy: 1.0e-5, max_step: 0.002}
initial:
  q: [0, 0.5, -0.2, 0.3, -0.6]
  qdot: [0.1, 0, 0, 0, 0]
controller:
  type: task_pd
  body: shovel
  point: [0.35, -0.3, 0]
  kp: 16
  kd: [8, 7, 6]
  posture: [0, 0.6, -0.3, 0.4, -0.7]
  null_kp: 3
  null_kd: 5
  dls_damping: 0.1
  reference:
    interpolation: pchip
    waypoints:
      - {t: 0, p: [4.53, -0.28, 0.0]}
      - {t: 4, p: [4.0, -0.28, 0.5]}
method:
  name: ap+
  alpha: 12000
  enable_damping: true
)";

// A joint-space scenario with the defaults left out.
const char* kJointPd = R"(name: joint
duration: 5
initial:
  q: [0, 0.5, -0.2, 0.3, -0.6]
controller:
  type: joint_pd
  kp: [8.0e5, 5.0e5, 1.5e5, 2.5e4, 6.0e3]
  kd: 1000
  gravity_compensation: false
  reference:
    interpolation: linear
    waypoints:
      - {t: 0, q: [0, 0.5, -0.2, 0.3, -0.6]}
      - {t: 4, q: [0.3, 0.7, -0.4, 0.8, -0.5]}
method:
  name: ap
  d0: 0.5
)";

// An open-loop torque schedule, evaluated continuously.
const char* kTorque = R"(name: torque
duration: 2
control_rate: continuous
initial:
  q: [0, 0.5, -0.2, 0.3, -0.6]
controller:
  type: torque_schedule
  schedule:
    points:
      - {t: 0, f: [0, 41542, 8814, -5998, 1227]}
      - {t: 1, f: [15000, 41542, 8814, -5998, 1227]}
method:
  name: none
)";

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "test bug: '" << from << "' not in the text";
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// Parses `text` and returns the error message ("" if it loaded).
std::string ErrorOf(const std::string& text) {
  try {
    ParseScenario("scenario.yaml", text);
  } catch (const model::InputError& e) {
    return e.what();
  }
  return "";
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void WriteFile(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream(path) << text;
}

// A fresh folder for files of one test.
fs::path TempFolder(const std::string& name) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("apverify_scenario_test_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// The task-space scenario loads with every value it sets.
TEST(Scenario, TaskPdLoads) {
  const Scenario s = ParseScenario("scenario.yaml", kTaskPd);
  EXPECT_EQ(s.name, "example");
  EXPECT_EQ(s.source, "scenario.yaml");
  EXPECT_EQ(s.robot().name, "m545");
  EXPECT_EQ(s.robot_path, model::BuiltinRobotPath());
  EXPECT_EQ(s.duration, 8);
  EXPECT_EQ(s.control_rate, 1000);
  EXPECT_EQ(s.trace_rate, 50);
  EXPECT_STREQ(ToString(s.integrator.type), "rk3");
  EXPECT_EQ(s.integrator.accuracy, 1e-5);
  EXPECT_EQ(s.integrator.max_step, 0.002);
  ASSERT_EQ(s.q0.size(), 5);
  EXPECT_EQ(s.q0[1], 0.5);
  ASSERT_EQ(s.qdot0.size(), 5);
  EXPECT_EQ(s.qdot0[0], 0.1);
  ASSERT_EQ(s.controller.type, ControllerSpec::Type::kTaskPd);
  EXPECT_STREQ(ToString(s.controller.type), "task_pd");
  const TaskPdParams& p = s.controller.task_pd;
  EXPECT_EQ(p.body, s.robot().FindBody("shovel"));
  EXPECT_EQ(p.p_B, Eigen::Vector3d(0.35, -0.3, 0));
  EXPECT_EQ(p.kp, Eigen::Vector3d::Constant(16));
  EXPECT_EQ(p.kd, Eigen::Vector3d(8, 7, 6));
  ASSERT_EQ(p.posture.size(), 5);
  EXPECT_EQ(p.posture[1], 0.6);
  EXPECT_EQ(p.null_kp, 3);
  EXPECT_EQ(p.null_kd, 5);
  EXPECT_EQ(p.dls_damping, 0.1);
  EXPECT_EQ(p.reference.interpolation(), Interpolation::kPchip);
  ASSERT_EQ(p.reference.times().size(), 2u);
  EXPECT_EQ(p.reference.times()[1], 4);
  EXPECT_EQ(p.reference.values()[1], Eigen::Vector3d(4.0, -0.28, 0.5));
  EXPECT_EQ(s.method, Method::kApPlus);
  EXPECT_EQ(s.params.ap_plus.alpha, 12000);
  EXPECT_EQ(s.params.ap_plus.d0, ApPlusParams().d0);  // a default
  EXPECT_TRUE(s.warnings.empty());
}

// The joint-space scenario loads, with the defaults for what it leaves out.
TEST(Scenario, JointPdLoadsWithDefaults) {
  const Scenario s = ParseScenario("scenario.yaml", kJointPd);
  EXPECT_EQ(s.robot().name, "m545");
  EXPECT_EQ(s.control_rate, 1000);
  EXPECT_EQ(s.trace_rate, 100);
  EXPECT_STREQ(ToString(s.integrator.type), "rk-merson");
  EXPECT_EQ(s.qdot0, Eigen::VectorXd::Zero(5));
  ASSERT_EQ(s.controller.type, ControllerSpec::Type::kJointPd);
  const JointPdParams& p = s.controller.joint_pd;
  ASSERT_EQ(p.kp.size(), 5);
  EXPECT_EQ(p.kp[0], 8.0e5);
  EXPECT_EQ(p.kd, Eigen::VectorXd::Constant(5, 1000));
  EXPECT_FALSE(p.gravity_compensation);
  EXPECT_EQ(p.reference.interpolation(), Interpolation::kLinear);
  EXPECT_EQ(p.reference.dim(), 5);
  EXPECT_EQ(s.method, Method::kAp);
  EXPECT_EQ(s.params.ap.d0, 0.5);
  EXPECT_EQ(s.params.ap.alpha, ApParams().alpha);
}

// The torque schedule loads; "continuous" is a control rate of 0; linear is the schedule's default.
TEST(Scenario, TorqueScheduleLoads) {
  const Scenario s = ParseScenario("scenario.yaml", kTorque);
  EXPECT_EQ(s.control_rate, 0);
  ASSERT_EQ(s.controller.type, ControllerSpec::Type::kTorqueSchedule);
  EXPECT_EQ(s.controller.torque_schedule.interpolation(), Interpolation::kLinear);
  EXPECT_EQ(s.controller.torque_schedule.dim(), 5);
  EXPECT_EQ(s.controller.torque_schedule.values()[1][0], 15000);
  EXPECT_EQ(s.method, Method::kNone);
}

// The loaded controllers can be built and computed.
TEST(Scenario, ControllersBuildFromScenario) {
  const Scenario s = ParseScenario("scenario.yaml", kTaskPd);
  EXPECT_NE(MakeTaskPdController(s.controller.task_pd, 5), nullptr);
  const Scenario j = ParseScenario("scenario.yaml", kJointPd);
  EXPECT_NE(MakeJointPdController(j.controller.joint_pd), nullptr);
}

// An unsafe parameter choice loads, with its warning.
TEST(Scenario, UnsafeParamsWarn) {
  const Scenario s =
      ParseScenario("scenario.yaml", Replace(kTaskPd, "  alpha: 12000\n", "  E_A_max: 9000\n"));
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_THAT(s.warnings[0].text, HasSubstr("E_A_max"));
  EXPECT_THAT(s.warnings[0].text, HasSubstr("UNSAFE"));
}

struct BadCase {
  const char* name;
  const char* text;  // the valid scenario to break
  const char* from;
  const char* to;
  const char* key;   // the dotted key (and value) the message must name
  const char* rule;  // a part of the rule
};

class BadScenario : public ::testing::TestWithParam<BadCase> {};

// Each bad scenario names its key, value and rule, with file:line.
TEST_P(BadScenario, MessageNamesKeyAndRule) {
  const BadCase& c = GetParam();
  const std::string msg = ErrorOf(Replace(c.text, c.from, c.to));
  ASSERT_FALSE(msg.empty()) << c.name << " was accepted";
  EXPECT_THAT(msg, HasSubstr(c.key)) << c.name;
  EXPECT_THAT(msg, HasSubstr(c.rule)) << c.name;
  EXPECT_THAT(msg, HasSubstr("scenario.yaml:")) << c.name;
}

INSTANTIATE_TEST_SUITE_P(
    AllRules, BadScenario,
    ::testing::Values(
        // ---- structure --------------------------------------------------------
        BadCase{"UnknownTopKey", kTaskPd, "name: example\n", "name: example\nspeed: 3\n",
                "speed = 3", "unknown key"},
        BadCase{"UnknownControllerKey", kTaskPd, "  null_kd: 5\n", "  null_kd: 5\n  ki: 1\n",
                "controller.ki", "unknown key"},
        BadCase{"UnknownInitialKey", kTaskPd, "  qdot: [0.1", "  qddot: [0.1", "initial.qddot",
                "unknown key"},
        BadCase{"MissingName", kTaskPd, "name: example\n", "", "name", "required key is missing"},
        BadCase{"MissingDuration", kTaskPd, "duration: 8\n", "", "duration",
                "required key is missing"},
        BadCase{"MissingInitial", kTorque, "initial:\n  q: [0, 0.5, -0.2, 0.3, -0.6]\n", "",
                "initial", "required key is missing"},
        BadCase{"MissingInitialQ", kTaskPd, "  q: [0, 0.5, -0.2, 0.3, -0.6]\n", "", "initial.q",
                "required key is missing"},
        BadCase{"MissingController", kTorque, "controller:\n  type: torque_schedule\n",
                "controlled:\n  type: torque_schedule\n", "controller",
                "required key is missing"},
        BadCase{"MissingMethod", kTorque, "method:\n  name: none\n", "", "method",
                "required key is missing"},
        BadCase{"MissingMethodName", kTaskPd, "  name: ap+\n", "", "method.name",
                "required key is missing"},
        BadCase{"MethodNotMap", kTorque, "method:\n  name: none\n", "method: ap+\n",
                "method = ap+", "must be a mapping"},
        // ---- numbers ------------------------------------------------------------
        BadCase{"WrongTypeDuration", kTaskPd, "duration: 8", "duration: long", "duration = long",
                "must be a number"},
        BadCase{"NegativeDuration", kTaskPd, "duration: 8", "duration: -1", "duration = -1",
                "must be > 0"},
        BadCase{"NaNDuration", kTaskPd, "duration: 8", "duration: .nan", "duration = .nan",
                "finite"},
        BadCase{"ZeroTraceRate", kTaskPd, "trace_rate: 50", "trace_rate: 0", "trace_rate = 0",
                "must be > 0"},
        BadCase{"WordControlRate", kTaskPd, "control_rate: 1000", "control_rate: fast",
                "control_rate = fast", "continuous"},
        BadCase{"NegativeControlRate", kTaskPd, "control_rate: 1000", "control_rate: -5",
                "control_rate = -5", "must be > 0"},
        BadCase{"InfiniteControlRate", kTaskPd, "control_rate: 1000", "control_rate: .inf",
                "control_rate = .inf", "finite"},
        // ---- integrator -----------------------------------------------------------
        BadCase{"BadIntegratorType", kTaskPd, "type: rk3", "type: rk9", "integrator.type = rk9",
                "must be rk-merson, rk3"},
        BadCase{"ZeroAccuracy", kTaskPd, "accuracy: 1.0e-5", "accuracy: 0",
                "integrator.accuracy = 0", "> 0 and < 1"},
        BadCase{"NegativeMaxStep", kTaskPd, "max_step: 0.002", "max_step: -0.1",
                "integrator.max_step = -0.1", "must be >= 0"},
        BadCase{"UnknownIntegratorKey", kTaskPd, "max_step: 0.002", "min_step: 0.002",
                "integrator.min_step", "unknown key"},
        BadCase{"IntegratorNotMap", kTaskPd,
                "integrator: {type: rk3, accuracy: 1.0e-5, max_step: 0.002}",
                "integrator: rk3", "integrator = rk3", "must be a mapping"},
        // ---- initial state -----------------------------------------------------------
        BadCase{"QWrongSize", kTaskPd, "  q: [0, 0.5, -0.2, 0.3, -0.6]", "  q: [0, 0.5, -0.2, 0.3]",
                "initial.q", "list of 5 numbers"},
        BadCase{"QOutsideLimits", kTaskPd, "  q: [0, 0.5, -0.2, 0.3, -0.6]",
                "  q: [0, 2.0, -0.2, 0.3, -0.6]", "initial.q[1] = 2.0", "joint limits"},
        BadCase{"QNaN", kTaskPd, "  q: [0, 0.5, -0.2, 0.3, -0.6]",
                "  q: [0, 0.5, -0.2, .nan, -0.6]", "initial.q[3] = .nan", "finite"},
        BadCase{"QdotWrongSize", kTaskPd, "qdot: [0.1, 0, 0, 0, 0]", "qdot: [0.1]", "initial.qdot",
                "list of 5 numbers"},
        BadCase{"QdotNotNumber", kTaskPd, "qdot: [0.1, 0, 0, 0, 0]", "qdot: [0.1, 0, x, 0, 0]",
                "initial.qdot[2] = x", "must be a number"},
        // ---- controller: task_pd ---------------------------------------------------
        BadCase{"BadControllerType", kTaskPd, "type: task_pd", "type: mpc",
                "controller.type = mpc", "task_pd, joint_pd or torque_schedule"},
        BadCase{"MissingControllerType", kTaskPd, "  type: task_pd\n", "", "controller.type",
                "required key is missing"},
        BadCase{"UnknownBody", kTaskPd, "body: shovel", "body: bucket",
                "controller.body = bucket", "names no body"},
        BadCase{"BaseBody", kTaskPd, "body: shovel", "body: chassis",
                "controller.body = chassis", "fixed base"},
        BadCase{"MissingBody", kTaskPd, "  body: shovel\n", "", "controller.body",
                "required key is missing"},
        BadCase{"MissingPoint", kTaskPd, "  point: [0.35, -0.3, 0]\n", "", "controller.point",
                "required key is missing"},
        BadCase{"PointWrongSize", kTaskPd, "point: [0.35, -0.3, 0]", "point: [0.35, -0.3]",
                "controller.point", "list of 3 numbers"},
        BadCase{"InfiniteKp", kTaskPd, "kp: 16", "kp: .inf", "controller.kp = .inf", "finite"},
        BadCase{"NegativeKp", kTaskPd, "kp: 16", "kp: -1", "controller.kp = -1", "must be >= 0"},
        BadCase{"KpWrongSize", kTaskPd, "kp: 16", "kp: [1, 2]", "controller.kp",
                "a number or a list of 3 numbers"},
        BadCase{"KdEntryNegative", kTaskPd, "kd: [8, 7, 6]", "kd: [8, -7, 6]",
                "controller.kd[1] = -7", "must be >= 0"},
        BadCase{"PostureWrongSize", kTaskPd, "posture: [0, 0.6, -0.3, 0.4, -0.7]",
                "posture: [0, 0.6]", "controller.posture", "list of 5 numbers"},
        BadCase{"PostureOutsideLimits", kTaskPd, "posture: [0, 0.6, -0.3, 0.4, -0.7]",
                "posture: [0, 0.6, -0.3, 0.4, -3]", "controller.posture[4] = -3",
                "joint limits [-2.295, 0.6417] of dof shovel"},
        BadCase{"NegativeNullKp", kTaskPd, "null_kp: 3", "null_kp: -3",
                "controller.null_kp = -3", "must be >= 0"},
        BadCase{"NegativeNullKd", kTaskPd, "null_kd: 5", "null_kd: -5",
                "controller.null_kd = -5", "must be >= 0"},
        BadCase{"NegativeDls", kTaskPd, "dls_damping: 0.1", "dls_damping: -0.1",
                "controller.dls_damping = -0.1", "must be >= 0"},
        // ---- references -------------------------------------------------------------
        BadCase{"MissingReference", kTaskPd, "  reference:\n", "  referenc:\n",
                "controller.reference", "required key is missing"},
        BadCase{"BadInterpolation", kTaskPd, "interpolation: pchip", "interpolation: cubic",
                "controller.reference.interpolation = cubic", "constant, linear or pchip"},
        BadCase{"MissingWaypoints", kTaskPd, "    waypoints:\n", "    points:\n",
                "controller.reference.waypoints", "required key is missing"},
        BadCase{"EmptyWaypoints", kTaskPd,
                "    waypoints:\n      - {t: 0, p: [4.53, -0.28, 0.0]}\n"
                "      - {t: 4, p: [4.0, -0.28, 0.5]}\n",
                "    waypoints: []\n", "controller.reference.waypoints", "non-empty list"},
        BadCase{"NonIncreasingTimes", kTaskPd, "{t: 4,", "{t: 0,",
                "controller.reference.waypoints[1].t = 0", "greater than the previous"},
        BadCase{"NegativeTime", kTaskPd, "{t: 0,", "{t: -1,",
                "controller.reference.waypoints[0].t = -1", "must be >= 0"},
        BadCase{"WaypointMissingT", kTaskPd, "{t: 4, p:", "{p:",
                "controller.reference.waypoints[1].t", "required key is missing"},
        BadCase{"WaypointWrongValueKey", kTaskPd, "{t: 0, p:", "{t: 0, q:",
                "controller.reference.waypoints[0].q", "unknown key"},
        BadCase{"WaypointPointWrongSize", kTaskPd, "p: [4.0, -0.28, 0.5]", "p: [4.0, -0.28]",
                "controller.reference.waypoints[1].p", "list of 3 numbers"},
        BadCase{"WaypointNotMap", kTaskPd, "      - {t: 4, p: [4.0, -0.28, 0.5]}",
                "      - 4", "controller.reference.waypoints[1] = 4", "must be a mapping"},
        // ---- controller: joint_pd -----------------------------------------------------
        BadCase{"JointKpWrongSize", kJointPd, "kp: [8.0e5, 5.0e5, 1.5e5, 2.5e4, 6.0e3]",
                "kp: [8.0e5, 5.0e5]", "controller.kp", "a number or a list of 5 numbers"},
        BadCase{"JointMissingKp", kJointPd, "  kp: [8.0e5, 5.0e5, 1.5e5, 2.5e4, 6.0e3]\n", "",
                "controller.kp", "required key is missing"},
        BadCase{"JointNegativeKd", kJointPd, "kd: 1000", "kd: -1000", "controller.kd = -1000",
                "must be >= 0"},
        BadCase{"JointGravityNotBool", kJointPd, "gravity_compensation: false",
                "gravity_compensation: no way", "controller.gravity_compensation = no way",
                "must be true or false"},
        BadCase{"JointTaskKey", kJointPd, "  gravity_compensation: false\n",
                "  gravity_compensation: false\n  body: shovel\n", "controller.body",
                "unknown key"},
        BadCase{"JointWaypointOutsideLimits", kJointPd, "q: [0.3, 0.7, -0.4, 0.8, -0.5]",
                "q: [0.3, 0.7, -0.4, 2.8, -0.5]",
                "controller.reference.waypoints[1].q[3] = 2.8", "joint limits"},
        BadCase{"JointWaypointWrongSize", kJointPd, "q: [0.3, 0.7, -0.4, 0.8, -0.5]",
                "q: [0.3, 0.7, -0.4, 0.8]", "controller.reference.waypoints[1].q",
                "list of 5 numbers"},
        // ---- controller: torque_schedule -----------------------------------------------
        BadCase{"TorqueMissingSchedule", kTorque, "  schedule:\n", "  schedul:\n",
                "controller.schedule", "required key is missing"},
        BadCase{"TorqueWaypointsKey", kTorque, "    points:\n", "    waypoints:\n",
                "controller.schedule.waypoints", "unknown key"},
        BadCase{"TorqueWrongSize", kTorque, "f: [15000, 41542, 8814, -5998, 1227]",
                "f: [15000, 41542]", "controller.schedule.points[1].f", "list of 5 numbers"},
        BadCase{"TorqueNotFinite", kTorque, "f: [15000, 41542, 8814, -5998, 1227]",
                "f: [15000, 41542, 8814, -.inf, 1227]",
                "controller.schedule.points[1].f[3] = -.inf", "finite"},
        // ---- method ---------------------------------------------------------------------
        BadCase{"BadMethod", kTaskPd, "name: ap+\n", "name: ap++\n", "method.name = ap++",
                "none, ap, ap+ or ap+switch"},
        BadCase{"MethodNegativeAlpha", kTaskPd, "alpha: 12000", "alpha: -5",
                "method.alpha = -5", "alpha > 0"},
        BadCase{"MethodAlphaNotNumber", kTaskPd, "alpha: 12000", "alpha: strong",
                "method.alpha = strong", "must be a number"},
        BadCase{"MethodDefaultConflict", kTaskPd, "alpha: 12000", "d_end: 0.3",
                "method.d_start = 0.2 (default)", "d_end < d_start"},
        BadCase{"MethodDEndNegative", kTaskPd, "alpha: 12000", "d_end: -0.1",
                "method.d_end = -0.1", "0 < d_end"},
        BadCase{"MethodGamma", kTaskPd, "alpha: 12000", "gamma: 1", "method.gamma = 1",
                "gamma > 1"},
        BadCase{"MethodEnergyOrder", kTaskPd, "alpha: 12000", "E_A_trans: 7000",
                "method.E_A_max = 6800 (default)", "E_A_trans < E_A_max"},
        BadCase{"MethodBoolWrong", kTaskPd, "enable_damping: true", "enable_damping: maybe",
                "method.enable_damping = maybe", "must be true or false"},
        BadCase{"MethodKeyOfOtherMethod", kJointPd, "  d0: 0.5\n", "  epsilon: 3\n",
                "method.epsilon = 3", "unknown key"},
        BadCase{"MethodApKappa", kJointPd, "  d0: 0.5\n", "  kappa: 0\n", "method.kappa = 0",
                "kappa > 0"},
        BadCase{"MethodNoneTakesNoParams", kTorque, "  name: none\n", "  name: none\n  d0: 1\n",
                "method.d0 = 1", "unknown key"},
        BadCase{"MethodUnknownKey", kTaskPd, "alpha: 12000", "beta: 3", "method.beta = 3",
                "unknown key"},
        // ---- robot -----------------------------------------------------------------------
        BadCase{"RobotFileMissing", kTaskPd, "robot: builtin", "robot: no_such_robot.yaml",
                "robot = no_such_robot.yaml", "cannot open the file"},
        BadCase{"RobotNotString", kTaskPd, "robot: builtin", "robot: [a, b]", "robot = [a, b]",
                "must be builtin, a robot file (.yaml or .urdf) or a map"}),
    [](const ::testing::TestParamInfo<BadCase>& info) { return std::string(info.param.name); });

// All problems are reported at once, each on its own line with its line number.
TEST(Scenario, ReportsEveryErrorAtOnce) {
  std::string text = Replace(kTaskPd, "duration: 8", "duration: -8");
  text = Replace(text, "body: shovel", "body: bucket");
  text = Replace(text, "alpha: 12000", "alpha: -1");
  text = Replace(text, "  q: [0, 0.5, -0.2, 0.3, -0.6]", "  q: [0, 0.5, -0.2, 0.3, 9]");
  try {
    ParseScenario("scenario.yaml", text);
    FAIL() << "accepted";
  } catch (const model::InputError& e) {
    ASSERT_EQ(e.messages().size(), 4u) << e.what();
    EXPECT_THAT(e.what(), HasSubstr("scenario.yaml:3:11: duration = -8; must be > 0"));
    EXPECT_THAT(e.what(), HasSubstr("controller.body = bucket"));
    EXPECT_THAT(e.what(), HasSubstr("method.alpha = -1"));
    EXPECT_THAT(e.what(), HasSubstr("scenario.yaml:8:"));  // the line of initial.q
  }
}

// Files that are not YAML, or not a mapping, are refused with their position.
TEST(Scenario, RejectsNonYamlAndNonMapping) {
  EXPECT_THAT(ErrorOf("name: [unclosed\n"), HasSubstr("not valid YAML"));
  EXPECT_THAT(ErrorOf("- a\n- b\n"), HasSubstr("must be a mapping"));
  EXPECT_THAT(ErrorOf(""), HasSubstr("must be a mapping"));
}

// A robot description named relative to the scenario's file is found there.
TEST(Scenario, RobotPathRelativeToTheScenario) {
  const fs::path dir = TempFolder("relative");
  WriteFile(dir / "robots" / "copy.yaml", ReadFile(model::BuiltinRobotPath()));
  WriteFile(dir / "scn.yaml", Replace(kTaskPd, "robot: builtin", "robot: robots/copy.yaml"));
  const Scenario s = LoadScenario((dir / "scn.yaml").string());
  EXPECT_EQ(fs::path(s.robot_path), dir / "robots" / "copy.yaml");
  EXPECT_EQ(s.robot().name, "m545");
  EXPECT_EQ(s.source, (dir / "scn.yaml").string());
  fs::remove_all(dir);
}

// The robot description's own errors are reported along with the scenario's.
TEST(Scenario, ReportsRobotDescriptionErrors) {
  const fs::path dir = TempFolder("bad_robot");
  WriteFile(dir / "bad.yaml",
            Replace(ReadFile(model::BuiltinRobotPath()), "mass: 700\n", "mass: -700\n"));
  WriteFile(dir / "scn.yaml", Replace(Replace(kTaskPd, "robot: builtin", "robot: bad.yaml"),
                                      "duration: 8", "duration: 0"));
  try {
    LoadScenario((dir / "scn.yaml").string());
    FAIL() << "accepted";
  } catch (const model::InputError& e) {
    const std::string msg = e.what();
    EXPECT_THAT(msg, HasSubstr("scn.yaml:2:8: robot = bad.yaml"));
    EXPECT_THAT(msg, HasSubstr("duration = 0"));
    EXPECT_THAT(msg, HasSubstr("bad.yaml:"));
    EXPECT_THAT(msg, HasSubstr("bodies[10].mass = -700; must be > 0"));
  }
  fs::remove_all(dir);
}

// A missing scenario file is an InputError naming the file.
TEST(Scenario, MissingFile) {
  try {
    LoadScenario("no_such_scenario.yaml");
    FAIL() << "accepted";
  } catch (const model::InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("no_such_scenario.yaml: cannot open the file"));
  }
}

// Every shipped scenario loads without errors or warnings.
TEST(Scenario, ShippedScenariosLoad) {
  int count = 0;
  for (const auto& entry : fs::directory_iterator(APVERIFY_SCENARIO_DIR)) {
    if (entry.path().extension() != ".yaml") continue;
    ++count;
    try {
      const Scenario s = LoadScenario(entry.path().string());
      EXPECT_EQ(s.name, entry.path().stem().string());
      EXPECT_TRUE(s.warnings.empty()) << entry.path();
      EXPECT_EQ(s.q0.size(), 5) << entry.path();
    } catch (const model::InputError& e) {
      ADD_FAILURE() << entry.path() << ":\n" << e.what();
    }
  }
  EXPECT_GE(count, 3);
  const Scenario task = LoadScenario(std::string(APVERIFY_SCENARIO_DIR) + "/m545_task_pd.yaml");
  EXPECT_EQ(task.controller.type, ControllerSpec::Type::kTaskPd);
  EXPECT_EQ(task.method, Method::kApPlus);
  EXPECT_EQ(task.controller.task_pd.reference.times().size(), 4u);
}

}  // namespace
}  // namespace apverify::analysis
