// The robot: block of scenarios and configs (model/robot_block.h): files and
// folders relative to the YAML file, package:// through its package_path and
// the command line's, the overrides, and every bad value named by its key.
#include <filesystem>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "model/package_path.h"
#include "model/robot_block.h"
#include "tests/model/temp_dir.h"

namespace apverify::model {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

class RobotBlock : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_.Write("robots/pkg_a/package.xml", "<package><name>arm_description</name></package>");
    dir_.Write("robots/pkg_a/urdf/arm.urdf", "<robot name='x'/>");
    dir_.Write("robots/pkg_a/arm.srdf", "<robot name='x'/>");
    dir_.Write("cfg/local.urdf", "<robot name='y'/>");
  }
  void TearDown() override { SetCommandLinePackagePaths({}); }
  // Reads the robot: block of `text` written as cfg/scenario.yaml.
  bool Read(const std::string& text, RobotSource* s, std::string* errors) {
    YamlReader r(dir_.Write("cfg/scenario.yaml", text));
    const bool ok = ReadRobotBlock(r, r.root(), s);
    for (const auto& e : r.errors()) *errors += e + "\n";
    return ok;
  }
  std::string Path(const std::string& rel) const { return (fs::path(dir_.path()) / rel).string(); }
  testing::TempDir dir_;
};

TEST_F(RobotBlock, AbsentOrBuiltinIsTheM545AndAFileIsRelativeToTheYaml) {
  RobotSource s;
  std::string e;
  ASSERT_TRUE(Read("name: x\n", &s, &e)) << e;
  EXPECT_EQ(s.path, BuiltinRobotPath());
  ASSERT_TRUE(Read("robot: builtin\n", &s, &e)) << e;
  EXPECT_EQ(s.path, BuiltinRobotPath());
  ASSERT_TRUE(Read("robot: local.urdf\n", &s, &e)) << e;
  EXPECT_EQ(fs::path(s.path), fs::path(Path("cfg/local.urdf")));
}

TEST_F(RobotBlock, MapWithPackagesAndOverrides) {
  RobotSource s;
  std::string e;
  ASSERT_TRUE(Read("robot:\n"
                   "  urdf: package://arm_description/urdf/arm.urdf\n"
                   "  srdf: ../robots/pkg_a/arm.srdf\n"
                   "  package_path: [../robots/pkg_a]\n"
                   "  freeze: {j3: 0.25}\n"
                   "  group_state: home\n"
                   "  effort: {j1: 40}\n"
                   "  velocity: {j2: 1.5}\n"
                   "  position_limits: {j1: [-1, 2]}\n",
                   &s, &e))
      << e;
  EXPECT_EQ(fs::weakly_canonical(s.path), fs::weakly_canonical(Path("robots/pkg_a/urdf/arm.urdf")));
  EXPECT_EQ(fs::weakly_canonical(s.srdf), fs::weakly_canonical(Path("robots/pkg_a/arm.srdf")));
  ASSERT_EQ(s.package_paths.size(), 1u);
  EXPECT_EQ(s.frozen_joints.at("j3"), 0.25);
  EXPECT_EQ(s.group_state, "home");
  EXPECT_EQ(s.effort_overrides.at("j1"), 40);
  EXPECT_EQ(s.velocity_overrides.at("j2"), 1.5);
  EXPECT_EQ(s.position_limit_overrides.at("j1"), std::make_pair(-1.0, 2.0));
  // The same robot named another way (the package found on the command
  // line's path instead) is the same source; another override is not.
  RobotSource t;
  SetCommandLinePackagePaths({Path("robots/pkg_a")});
  ASSERT_TRUE(Read("robot:\n  urdf: package://arm_description/urdf/arm.urdf\n"
                   "  srdf: ../robots/pkg_a/./arm.srdf\n  freeze: {j3: 0.25}\n"
                   "  group_state: home\n  effort: {j1: 40}\n  velocity: {j2: 1.5}\n"
                   "  position_limits: {j1: [-1, 2]}\n",
                   &t, &e))
      << e;
  EXPECT_TRUE(SameRobotSource(s, t));
  t.effort_overrides["j1"] = 41;
  EXPECT_FALSE(SameRobotSource(s, t));
}

TEST_F(RobotBlock, EveryBadValueIsNamedByItsKey) {
  RobotSource s;
  std::string e;
  EXPECT_FALSE(Read("robot:\n  urdf: local.urdf\n  file: local.urdf\n  effort: {j1: 0}\n"
                    "  velocity: {j1: .nan}\n  position_limits: {j1: [2, 1], j2: [1]}\n"
                    "  package_path: no_such_dir\n  colour: red\n",
                    &s, &e));
  EXPECT_THAT(e, HasSubstr("needs exactly one of urdf: (a URDF) and file:"));
  EXPECT_THAT(e, HasSubstr("robot.effort.j1 = 0; must be > 0"));
  EXPECT_THAT(e, HasSubstr("robot.velocity.j1"));
  EXPECT_THAT(e, HasSubstr("robot.position_limits.j1 = [2, 1]; lower must be < upper"));
  EXPECT_THAT(e, HasSubstr("robot.position_limits.j2"));
  EXPECT_THAT(e, HasSubstr("robot.package_path = no_such_dir; no such folder"));
  EXPECT_THAT(e, HasSubstr("robot.colour = red; unknown key"));
  e.clear();
  EXPECT_FALSE(Read("robot:\n  urdf: package://nowhere/arm.urdf\n", &s, &e));
  EXPECT_THAT(e, HasSubstr("scenario.yaml:2:9: robot.urdf"));
  EXPECT_THAT(e, HasSubstr("package 'nowhere' not found"));
  e.clear();
  EXPECT_FALSE(Read("robot:\n  urdf: local.yaml\n", &s, &e));
  EXPECT_THAT(e, HasSubstr("must name a .urdf file"));
}

// A scenario written elsewhere (a counterexample's) still names the same
// files: relative names made absolute, package:// kept.
TEST_F(RobotBlock, AbsoluteBlockKeepsPackagesAndFixesRelativePaths) {
  const YAML::Node n = YAML::Load(
      "{urdf: package://arm_description/urdf/arm.urdf, srdf: ../robots/pkg_a/arm.srdf, "
      "package_path: [../robots/pkg_a], effort: {j1: 40}}");
  const YAML::Node a = AbsoluteRobotBlock(n, Path("cfg"));
  EXPECT_EQ(a["urdf"].as<std::string>(), "package://arm_description/urdf/arm.urdf");
  EXPECT_EQ(a["srdf"].as<std::string>(), Path("robots/pkg_a/arm.srdf"));
  EXPECT_EQ(a["package_path"][0].as<std::string>(), Path("robots/pkg_a"));
  EXPECT_EQ(a["effort"]["j1"].as<double>(), 40);
  EXPECT_EQ(AbsoluteRobotBlock(YAML::Node("local.urdf"), Path("cfg")).as<std::string>(),
            Path("cfg/local.urdf"));
  EXPECT_EQ(AbsoluteRobotBlock(YAML::Node("builtin"), Path("cfg")).as<std::string>(), "builtin");
}

}  // namespace
}  // namespace apverify::model
