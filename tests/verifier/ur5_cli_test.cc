// The UR5 of the public example-robot-data collection (../shared/robots) end
// to end through the command line, with the shipped UR5 scenarios and
// configs (analysis/scenarios/ur5, certify/ur5_*): model show and pairs,
// AP against AP+ on full torque into a self-collision, the falsifier on a
// mutant and on correct AP+, and certify PASS and FAIL naming the robot's
// file and hash. Skipped when the collection is not there.
#include <unistd.h>

#include <filesystem>
#include <string>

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

const std::string kRobots = APVERIFY_SHARED_ROBOTS_DIR;
const std::string kUr = kRobots + "/example-robot-data/robots/ur_description";
const std::string kScenarios = std::string(APVERIFY_SCENARIO_DIR) + "/ur5";

class Ur5CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!fs::is_directory(kUr)) GTEST_SKIP() << kUr << " is not there";
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("apverify_ur5_cli_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ignored;
    if (!dir_.empty() && !HasFailure()) fs::remove_all(dir_, ignored);
  }
  // `apverify ARGS --package-path ROBOTS`, without ROS_PACKAGE_PATH.
  CommandResult Apverify(const std::string& args) const {
    return test::RunCommand(std::string("env -u ROS_PACKAGE_PATH '") + APVERIFY_BIN + "' " +
                                args + " --package-path '" + kRobots + "'",
                            (dir_ / "stderr.txt").string());
  }
  static std::string Robot(bool srdf = true) {
    return "--robot '" + kUr + "/urdf/ur5_robot.urdf'" +
           (srdf ? " --srdf '" + kUr + "/srdf/ur5.srdf'" : std::string());
  }
  std::string Out(const std::string& name) const { return "'" + (dir_ / name).string() + "'"; }
  fs::path dir_;
};

// 6 dofs, the URDF's mass (summed here from its text), 21 pairs less the 6
// parent-child pairs less the SRDF's 4 others = 11; the SRDF's 10 listed.
TEST_F(Ur5CliTest, ModelShowGivesTheUrdfsRobot) {
  const CommandResult r = Apverify("model show " + Robot() + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json m = json::parse(r.out);
  EXPECT_EQ(m["dof"], 6);
  EXPECT_NEAR(m["total_mass"].get<double>(),
              test::UrdfMassSum(ReadFile(kUr + "/urdf/ur5_robot.urdf")), 1e-9);
  EXPECT_EQ(m["disabled_collisions"].size(), 10u);
  EXPECT_EQ(m["collision_pairs"], 11);
  const json no_srdf = json::parse(Apverify("model show " + Robot(false) + " --json").out);
  EXPECT_EQ(no_srdf["collision_pairs"], 15);
}

// model pairs --sample: with the SRDF no pair is always in contact or never
// near; without it, at d0 = 1 cm, the wrist 1 - wrist 3 pair (which the
// SRDF disables) is flagged as never within d0.
TEST_F(Ur5CliTest, PairSurveyFlagsWhatTheSrdfDisables) {
  const CommandResult with = Apverify("model pairs " + Robot() + " --sample 300 --d0 0.01");
  ASSERT_EQ(with.exit_code, 0) << with.err;
  EXPECT_THAT(with.out, Not(HasSubstr("never within d0")));
  EXPECT_THAT(with.out, Not(HasSubstr("always in contact")));
  const CommandResult without =
      Apverify("model pairs " + Robot(false) + " --sample 300 --d0 0.01 --json");
  ASSERT_EQ(without.exit_code, 0) << without.err;
  bool flagged = false;
  const json survey = json::parse(without.out);
  for (const json& p : survey["pairs"])
    if (p["a"] == "wrist_1_link" && p["b"] == "wrist_3_link")
      flagged = p["verdict"] == "never within d0";
  EXPECT_TRUE(flagged) << without.out;
}

// Full torque on the elbow into a self-collision: AP (the mutant) collides,
// exit 1; AP+ keeps the arm apart and E_A below alpha d0, exit 0.
TEST_F(Ur5CliTest, FullTorqueApCollidesApPlusDoesNot) {
  const CommandResult ap = Apverify("simulate '" + kScenarios +
                                    "/mutants/ur5_ap_baseline.yaml' --json --out " + Out("ap"));
  EXPECT_EQ(ap.exit_code, 1) << ap.err;
  EXPECT_TRUE(json::parse(ap.out)["collided"].get<bool>()) << ap.out;
  const CommandResult plus =
      Apverify("simulate '" + kScenarios + "/ur5_full_torque.yaml' --json --out " + Out("plus"));
  ASSERT_EQ(plus.exit_code, 0) << plus.err;
  const json s = json::parse(plus.out);
  EXPECT_FALSE(s["collided"].get<bool>());
  EXPECT_GT(s["min_distance"].get<double>(), 0.02);
  EXPECT_EQ(s["energy_bound"].get<double>(), 0.1 * 100);  // V_c_hat = d0 alpha = 10 J
  EXPECT_LT(s["max_energy"].get<double>(), 0.1 * 100);
}

// The falsifier finds a violation of the 50 Hz mutant, none of correct AP+
// (the control case) within the same budget.
TEST_F(Ur5CliTest, FalsifierBreaksTheMutantNotTheControl) {
  const CommandResult m = Apverify("falsify '" + kScenarios +
                                   "/mutants/ur5_low_rate.yaml' --budget 20 --out " + Out("m"));
  EXPECT_EQ(m.exit_code, 1) << m.out << m.err;
  EXPECT_THAT(m.out, HasSubstr("FALSIFIED"));
  EXPECT_TRUE(fs::exists(dir_ / "m/counterexample.json"));
  const CommandResult c = Apverify("falsify '" + kScenarios +
                                   "/ur5_falsify_control.yaml' --budget 20 --out " + Out("c"));
  EXPECT_EQ(c.exit_code, 0) << c.out << c.err;
  EXPECT_THAT(c.out, HasSubstr("no violation found after 20 simulations"));
  // The counterexample replays from the scenario as it is.
  const CommandResult rep = Apverify("replay " + Out("m/counterexample.json"));
  EXPECT_THAT(rep.out, HasSubstr("counterexample.json: reproduced")) << rep.out << rep.err;
}

// certify on the UR5 (the quick configs of tests/data/certify): PASS for AP+,
// FAIL for the energy-ceiling mutant; the evidence names the robot's URDF,
// SRDF and the hash of its files.
TEST_F(Ur5CliTest, CertifyPassesApPlusAndFailsTheMutant) {
  const std::string data = std::string(APVERIFY_TEST_DATA_DIR) + "/certify/";
  const CommandResult pass =
      Apverify("certify '" + data + "ur5_quick.yaml' --no-plots --out " + Out("pass"));
  ASSERT_EQ(pass.exit_code, 0) << pass.out << pass.err;
  EXPECT_THAT(pass.out, HasSubstr("verdict: PASS"));
  const json e = json::parse(ReadFile((dir_ / "pass/evidence.json").string()));
  EXPECT_EQ(e["robot"]["name"], "ur5");
  EXPECT_EQ(fs::path(e["robot"]["file"].get<std::string>()).filename(), "ur5_robot.urdf");
  EXPECT_EQ(fs::path(e["robot"]["srdf"].get<std::string>()).filename(), "ur5.srdf");
  const std::string hash = e["robot"]["hash"];
  EXPECT_EQ(hash.size(), 16u);
  const std::string html = ReadFile((dir_ / "pass/report.html").string());
  EXPECT_THAT(html, HasSubstr("ur5_robot.urdf"));
  EXPECT_THAT(html, HasSubstr(hash));

  const CommandResult fail =
      Apverify("certify '" + data + "ur5_quick_mutant.yaml' --no-plots --out " + Out("fail"));
  EXPECT_EQ(fail.exit_code, 1) << fail.out << fail.err;
  EXPECT_THAT(fail.out, HasSubstr("verdict: FAIL"));
}

}  // namespace
}  // namespace apverify::verifier
