// A user's own robot through the command line: URDF, SRDF and packages on the
// model commands, `model export` both ways, a scenario's robot: block, and
// bad robot inputs (exit 2, each naming the element). The test arm of
// tests/data/urdf always; the UR5 of ../shared/robots end to end when that
// folder is there (tests/verifier/ur5_cli_test.cc).
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/support/run_command.h"
#include "tests/support/urdf_mass.h"

namespace apverify::verifier {
namespace {

using nlohmann::json;
using test::CommandResult;
using test::ReadFile;
using ::testing::HasSubstr;
using ::testing::Not;
namespace fs = std::filesystem;

const std::string kData = std::string(APVERIFY_TEST_DATA_DIR) + "/urdf";

using test::UrdfMassSum;

class RobotCliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("apverify_robot_cli_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    // A copy of the test arm (URDF, SRDF, its package and meshes) to edit.
    fs::copy(kData, dir_ / "urdf", fs::copy_options::recursive);
  }
  void TearDown() override {
    std::error_code ignored;
    if (!HasFailure()) fs::remove_all(dir_, ignored);
  }
  // `apverify ARGS` without ROS_PACKAGE_PATH (only what the test names counts).
  CommandResult Apverify(const std::string& args) const {
    return test::RunCommand(std::string("env -u ROS_PACKAGE_PATH '") + APVERIFY_BIN + "' " + args,
                            (dir_ / "stderr.txt").string());
  }
  static json Json(const CommandResult& r) {
    try {
      return json::parse(r.out);
    } catch (const std::exception& e) {
      ADD_FAILURE() << "not JSON: " << e.what() << "\n" << r.out << r.err;
      return json();
    }
  }
  std::string Arm() const { return (dir_ / "urdf/arm.urdf").string(); }
  std::string ArmFlags() const {
    return "--robot '" + Arm() + "' --srdf '" + (dir_ / "urdf/arm.srdf").string() +
           "' --package-path '" + (dir_ / "urdf/arm_pkg").string() + "'";
  }
  // Writes the arm's URDF with `from` replaced by `to` (which must occur).
  std::string EditedArm(const std::string& name, const std::string& from, const std::string& to) {
    std::string text = ReadFile(Arm());
    const size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
    const fs::path p = dir_ / "urdf" / name;
    std::ofstream(p) << text;
    return p.string();
  }
  fs::path dir_;
};

// model show of a URDF with its SRDF and package: the dofs, the mass the URDF
// gives, the SRDF's pairs (one dropped: both links fold into one body), and
// every collision piece as its hull, never smaller than what it stands for.
TEST_F(RobotCliTest, ModelShowReadsUrdfSrdfAndPackages) {
  const CommandResult r = Apverify("model show " + ArmFlags() + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json m = Json(r);
  EXPECT_EQ(m["dof"], 3);
  EXPECT_NEAR(m["total_mass"].get<double>(), UrdfMassSum(ReadFile(Arm())), 1e-12);
  EXPECT_NEAR(m["total_mass"].get<double>(), 8.5, 1e-12);
  ASSERT_EQ(m["disabled_collisions"].size(), 2u);
  int meshes = 0;
  for (const json& b : m["bodies"])
    for (const json& p : b["pieces"]) {
      EXPECT_GE(p["hull_volume"].get<double>(), p["source_volume"].get<double>() * (1 - 1e-9))
          << b["name"] << " " << p["source"];
      if (p["file"].get<std::string>().find("link2.stl") != std::string::npos) ++meshes;
    }
  EXPECT_EQ(meshes, 1);  // resolved through package://arm_description
  const CommandResult text = Apverify("model show " + ArmFlags());
  EXPECT_THAT(text.out, HasSubstr("each counts as its convex hull"));
  EXPECT_THAT(text.out, HasSubstr("2 disabled collision pairs"));
  // Joints held by --freeze or by an SRDF group state leave the dofs.
  const json frozen = Json(Apverify("model show " + ArmFlags() + " --freeze j3=0.1 --json"));
  EXPECT_EQ(frozen["dof"], 2);
  const json folded = Json(Apverify("model show " + ArmFlags() + " --group-state folded --json"));
  EXPECT_EQ(folded["dof"], 1);
  const CommandResult bad = Apverify("model show " + ArmFlags() + " --freeze j3");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(bad.err, HasSubstr("--freeze = j3"));
}

// Each bad robot input exits 2 with a message naming the element.
TEST_F(RobotCliTest, BadRobotInputsNameTheElementAndExitTwo) {
  const std::string pkg = " --package-path '" + (dir_ / "urdf/arm_pkg").string() + "'";
  struct Case {
    std::string what, file, extra, expect1, expect2;
  };
  std::ofstream(dir_ / "urdf/flat.stl")
      << "solid flat\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n"
         "vertex 0 1 0\nendloop\nendfacet\nendsolid flat\n";
  std::ofstream(dir_ / "urdf/not_xml.urdf") << "robot: this is YAML, not a URDF\n";
  std::ofstream(dir_ / "urdf/bad_pair.srdf")
      << "<?xml version=\"1.0\"?>\n<robot name=\"test_arm\">\n"
         "  <disable_collisions link1=\"base\" link2=\"no_such_link\" reason=\"Never\"/>\n"
         "</robot>\n";
  const std::vector<Case> cases = {
      {"floating joint", EditedArm("floating.urdf", "name=\"j2\" type=\"revolute\"",
                                   "name=\"j2\" type=\"floating\""), pkg, "j2", "floating"},
      {"no inertial", EditedArm("no_inertial.urdf", "<mass value=\"1\"/>", "<mass value=\"0\"/>"),
       pkg, "link2", "mass"},
      {"unresolved package", Arm(), "", "arm_description", "package"},
      {"missing mesh", EditedArm("missing_mesh.urdf", "meshes/tool.obj", "meshes/none.obj"), pkg,
       "none.obj", "tool"},
      {"degenerate mesh", EditedArm("flat_mesh.urdf", "meshes/tool.obj", "flat.stl"), pkg,
       "flat.stl", "tool"},
      {"not XML", (dir_ / "urdf/not_xml.urdf").string(), "", "not_xml.urdf", "XML"},
      {"unknown link in an SRDF pair", Arm(),
       pkg + " --srdf '" + (dir_ / "urdf/bad_pair.srdf").string() + "'", "no_such_link",
       "bad_pair.srdf"},
  };
  for (const Case& c : cases) {
    const CommandResult r = Apverify("model check '" + c.file + "'" + c.extra);
    EXPECT_EQ(r.exit_code, 2) << c.what << "\n" << r.out << r.err;
    EXPECT_THAT(r.err, HasSubstr(c.expect1)) << c.what;
    EXPECT_THAT(r.err, HasSubstr(c.expect2)) << c.what;
    EXPECT_THAT(r.err, Not(HasSubstr("terminate"))) << c.what;
  }
}

// model export: the M545 as a URDF (with its SRDF and meshes) and read back
// is the same robot on the command line (dofs, limits, mass, pairs, d* at
// three configurations); a URDF exported to YAML and read back likewise.
TEST_F(RobotCliTest, ExportBothWaysGivesTheSameRobot) {
  const fs::path urdf = dir_ / "export/m545.urdf";
  const CommandResult ex = Apverify("model export --urdf --out '" + urdf.string() + "'");
  ASSERT_EQ(ex.exit_code, 0) << ex.err;
  ASSERT_TRUE(fs::exists(dir_ / "export/m545.srdf"));
  ASSERT_TRUE(fs::is_directory(dir_ / "export/m545_meshes"));
  const std::string copy = "--robot '" + urdf.string() + "' --srdf '" +
                           (dir_ / "export/m545.srdf").string() + "'";
  const json a = Json(Apverify("model show --json"));
  const json b = Json(Apverify("model show " + copy + " --json"));
  EXPECT_EQ(b["dof"], a["dof"]);
  EXPECT_DOUBLE_EQ(b["total_mass"].get<double>(), a["total_mass"].get<double>());
  EXPECT_EQ(b["collision_pairs"], a["collision_pairs"]);
  ASSERT_EQ(b["joints"].size(), a["joints"].size());
  for (size_t j = 0; j < a["joints"].size(); ++j)
    for (const char* k : {"name", "type", "lower", "upper", "effort", "damping"})
      EXPECT_EQ(b["joints"][j].value(k, json()), a["joints"][j].value(k, json())) << j << k;
  for (const char* q : {"0,0.5,-0.2,0.3,-0.6", "-0.41,1.2172,-1.0082,-0.0067,-0.5966",
                        "1,0,-1,0.5,0.5"}) {
    const json da = Json(Apverify(std::string("distance --q=") + q + " --json"));
    const json db = Json(Apverify(std::string("distance --q=") + q + " " + copy + " --json"));
    EXPECT_NEAR(db["d_star"].get<double>(), da["d_star"].get<double>(), 1e-9) << q;
  }

  const fs::path yaml = dir_ / "export/arm.yaml";
  ASSERT_EQ(Apverify("model export " + ArmFlags() + " --out '" + yaml.string() + "'").exit_code, 0);
  const json u = Json(Apverify("model show " + ArmFlags() + " --json"));
  const json y = Json(Apverify("model show --robot '" + yaml.string() + "' --json"));
  EXPECT_EQ(y["dof"], u["dof"]);
  EXPECT_DOUBLE_EQ(y["total_mass"].get<double>(), u["total_mass"].get<double>());
  EXPECT_EQ(y["collision_pairs"], u["collision_pairs"]);
  // The output's format follows its extension, and a wrong one is bad input.
  const CommandResult wrong = Apverify("model export --out '" + (dir_ / "x.txt").string() + "'");
  EXPECT_EQ(wrong.exit_code, 2);
  EXPECT_THAT(wrong.err, HasSubstr("--out"));
  EXPECT_FALSE(fs::exists(dir_ / "x.txt"));
}

// A scenario's robot: block names a URDF, its SRDF and package folder
// (relative to the scenario) and overrides; a bad block names the key.
TEST_F(RobotCliTest, ScenarioRobotBlock) {
  const std::string body = R"(
duration: 0.5
control_rate: 500
initial: {q: [0, 0.2, 0.05]}
controller:
  type: joint_pd
  kp: [50, 50, 200]
  kd: [10, 10, 40]
  reference: {interpolation: constant, waypoints: [{t: 0, q: [0, 0.2, 0.05]}]}
method: {name: none}
)";
  const fs::path ok = dir_ / "urdf/ok.yaml";
  std::ofstream(ok) << "name: arm_hold\nrobot:\n  urdf: arm.urdf\n  srdf: arm.srdf\n"
                       "  package_path: arm_pkg\n  effort: {j1: 40}\n" << body;
  const CommandResult r =
      Apverify("simulate '" + ok.string() + "' --json --out '" + (dir_ / "sim").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const json s = Json(r);
  EXPECT_EQ(s["robot"], "test_arm");

  const fs::path bad = dir_ / "urdf/bad.yaml";
  std::ofstream(bad) << "name: arm_bad\nrobot:\n  urdf: arm.urdf\n  srdff: arm.srdf\n"
                        "  package_path: no_such_folder\n" << body;
  const CommandResult e = Apverify("simulate '" + bad.string() + "'");
  EXPECT_EQ(e.exit_code, 2);
  EXPECT_THAT(e.err, HasSubstr("bad.yaml:4"));
  EXPECT_THAT(e.err, HasSubstr("srdff"));
  EXPECT_THAT(e.err, HasSubstr("no_such_folder"));
}

}  // namespace
}  // namespace apverify::verifier
