// End-to-end tests of what a run may claim: parameters are explicit for any
// robot but the built-in M545 (and say where they came from), simulate's exit
// status follows the run, falsify searches with the benchmark's configuration
// unless told otherwise, and a saturated search says the guarantee's
// assumption was not met.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/support/run_command.h"

namespace apverify::verifier {
namespace {

using nlohmann::json;
using ::testing::HasSubstr;
using ::testing::Not;
namespace fs = std::filesystem;

class RunsCliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("apverify_runs_cli_test_" + std::to_string(::getpid()) + "_" + info->name());
    fs::create_directories(dir_);
    // Another robot: the M545's description under another name (any edit
    // makes it a robot of its own, without Table 1).
    std::string robot = test::ReadFile(fs::path(APVERIFY_DATA_DIR) / "m545.yaml");
    const size_t at = robot.find("name: m545\n");
    robot.replace(at, 11, "name: m545_copy\n");
    std::ofstream(dir_ / "other.yaml") << robot;
  }
  void TearDown() override {
    std::error_code ignored;
    fs::remove_all(dir_, ignored);
  }
  test::CommandResult Apverify(const std::string& args) const {
    return test::RunCommand(std::string("'") + APVERIFY_BIN + "' " + args,
                            (dir_ / "stderr.txt").string());
  }
  // A 0.3 s hold of the start posture on `robot` under `method_block`.
  fs::path Scenario(const std::string& name, const std::string& robot,
                    const std::string& method_block) const {
    const fs::path p = dir_ / (name + ".yaml");
    std::ofstream(p) << "name: " << name << "\nrobot: " << robot
                     << "\nduration: 0.3\ninitial:\n  q: [0, 0.5, -0.2, 0.3, -0.6]\n"
                        "controller:\n  type: joint_pd\n  kp: 200000\n  kd: 50000\n"
                        "  reference:\n    waypoints:\n      - {t: 0, q: [0, 0.5, -0.2, 0.3, -0.6]}\n"
                     << method_block;
    return p;
  }
  fs::path dir_;
};

// Every numeric AP+ key, with values other than Table 1's.
constexpr char kApPlusBlock[] =
    "method:\n  name: ap+\n  d0: 0.7\n  d_start: 0.45\n  d_end: 0.15\n  alpha: 9000\n"
    "  kappa: 9000\n  epsilon: 0.02\n  E_A_trans: 5500\n  E_A_max: 6000\n  a_max: 2.5\n"
    "  f_max: 9000\n  gamma: 2\n";
constexpr char kApBlock[] = "method:\n  name: ap\n  d0: 0.7\n  alpha: 8000\n  kappa: 20000\n";

TEST_F(RunsCliTest, AnotherRobotWithoutParametersExitsTwoNamingThem) {
  const fs::path s = Scenario("bare", "other.yaml", "method:\n  name: ap+\n");
  const auto r = Apverify("simulate '" + s.string() + "' --out '" + (dir_ / "o").string() + "'");
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  EXPECT_THAT(r.err, HasSubstr("bare.yaml:"));
  for (const char* key : {"d0", "d_start", "d_end", "alpha", "kappa", "epsilon", "E_A_trans",
                          "E_A_max", "a_max", "f_max", "gamma"})
    EXPECT_THAT(r.err, HasSubstr(key)) << key;
  EXPECT_THAT(r.err, HasSubstr("no default safety parameters"));
  EXPECT_FALSE(fs::exists(dir_ / "o" / "summary.json"));
  // The same scenario on the built-in M545 runs with Table 1, and says so.
  const fs::path b = Scenario("builtin", "builtin", "method:\n  name: ap+\n");
  const auto ok = Apverify("simulate '" + b.string() + "' --out '" + (dir_ / "b").string() + "'");
  ASSERT_EQ(ok.exit_code, 0) << ok.err;
  const json j = json::parse(test::ReadFile(dir_ / "b" / "summary.json"));
  EXPECT_EQ(j.at("parameters_source"), "Table 1 (the built-in M545's defaults)");
  EXPECT_EQ(j.at("parameters").at("E_A_max"), 6800.0);  // Table 1, by hand
}

TEST_F(RunsCliTest, SwitchingTheLawNeedsItsParameters) {
  const fs::path s = Scenario("plus", "other.yaml", kApPlusBlock);
  // Its own law: the file's values, and the file named as their source.
  const auto own = Apverify("simulate '" + s.string() + "' --out '" + (dir_ / "own").string() + "'");
  ASSERT_EQ(own.exit_code, 0) << own.err;
  const json j = json::parse(test::ReadFile(dir_ / "own" / "summary.json"));
  EXPECT_EQ(j.at("method"), "ap+");
  EXPECT_THAT(j.at("parameters_source").get<std::string>(), HasSubstr("plus.yaml:"));
  const json& p = j.at("parameters");
  EXPECT_EQ(p.at("d0"), 0.7);
  EXPECT_EQ(p.at("E_A_trans"), 5500.0);
  EXPECT_EQ(p.at("E_A_max"), 6000.0);
  EXPECT_EQ(p.at("f_max"), 9000.0);
  EXPECT_EQ(p.at("gamma"), 2.0);
  EXPECT_THAT(own.out, HasSubstr("parameters: "));

  // --method ap without AP parameters: exit 2, the keys named, nothing written.
  const auto ap = Apverify("simulate '" + s.string() + "' --method ap --out '" +
                           (dir_ / "ap").string() + "'");
  EXPECT_EQ(ap.exit_code, 2) << ap.out << ap.err;
  EXPECT_THAT(ap.err, HasSubstr("--method = ap"));
  EXPECT_THAT(ap.err, HasSubstr("d0, alpha, kappa"));
  EXPECT_THAT(ap.err, HasSubstr("--params"));
  EXPECT_FALSE(fs::exists(dir_ / "ap" / "summary.json"));

  // With --params: that file's values, and the file named.
  const fs::path params = dir_ / "ap_params.yaml";
  std::ofstream(params) << kApBlock;
  const auto with = Apverify("simulate '" + s.string() + "' --method ap --params '" +
                             params.string() + "' --out '" + (dir_ / "apf").string() + "'");
  ASSERT_EQ(with.exit_code == 0 || with.exit_code == 1, true) << with.err;
  EXPECT_THAT(with.err, HasSubstr("method ap, parameters: " + params.string() + ":2 (method)"));
  const json a = json::parse(test::ReadFile(dir_ / "apf" / "summary.json"));
  EXPECT_EQ(a.at("method"), "ap");
  EXPECT_EQ(a.at("parameters").at("kappa"), 20000.0);
  EXPECT_EQ(a.at("parameters").at("alpha"), 8000.0);
  EXPECT_THAT(a.at("parameters_source").get<std::string>(), HasSubstr("ap_params.yaml:2 (method)"));

  // ap+ to ap+switch keeps the scenario's parameters (the same law's).
  const auto sw = Apverify("simulate '" + s.string() + "' --method ap+switch --out '" +
                           (dir_ / "sw").string() + "'");
  ASSERT_EQ(sw.exit_code, 0) << sw.err;
  const json w = json::parse(test::ReadFile(dir_ / "sw" / "summary.json"));
  EXPECT_EQ(w.at("parameters").at("E_A_max"), 6000.0);
  EXPECT_THAT(w.at("parameters_source").get<std::string>(), HasSubstr("plus.yaml:"));

  // On the built-in M545, --method ap takes Table 1 and prints it.
  const fs::path b = Scenario("builtin", "builtin", kApPlusBlock);
  const auto t1 = Apverify("simulate '" + b.string() + "' --method ap --out '" +
                           (dir_ / "t1").string() + "'");
  ASSERT_TRUE(t1.exit_code == 0 || t1.exit_code == 1) << t1.err;
  EXPECT_THAT(t1.err, HasSubstr("method ap, parameters: Table 1"));
  const json t = json::parse(test::ReadFile(dir_ / "t1" / "summary.json"));
  EXPECT_EQ(t.at("parameters").at("alpha"), 25000.0);  // Table 1's AP alpha [N/m]
  EXPECT_EQ(t.at("parameters").at("kappa"), 10000.0);  // [N s/m]
}

// simulate exits 1 when the run collides (AP under experiment 1's full
// force), 0 when it stays clear below the bound; the trace leaves V_c_hat
// empty under no module instead of printing inf.
TEST_F(RunsCliTest, SimulateExitStatusFollowsTheRun) {
  const std::string exp1 = std::string(APVERIFY_SCENARIO_DIR) + "/exp1_full_force.yaml";
  const auto ap = Apverify("simulate '" + exp1 + "' --method ap --out '" +
                           (dir_ / "ap").string() + "'");
  EXPECT_EQ(ap.exit_code, 1) << ap.out << ap.err;
  EXPECT_THAT(ap.out, HasSubstr("COLLISION"));
  EXPECT_TRUE(json::parse(test::ReadFile(dir_ / "ap" / "summary.json")).at("collided"));
  const auto plus = Apverify("simulate '" + exp1 + "' --out '" + (dir_ / "plus").string() + "'");
  EXPECT_EQ(plus.exit_code, 0) << plus.out << plus.err;

  const fs::path s = Scenario("none", "builtin", "method:\n  name: none\n");
  const auto none = Apverify("simulate '" + s.string() + "' --out '" + (dir_ / "n").string() + "'");
  ASSERT_EQ(none.exit_code, 0) << none.err;
  const std::string csv = test::ReadFile(dir_ / "n" / "trace.csv");
  EXPECT_THAT(csv, Not(HasSubstr("inf")));
  EXPECT_THAT(csv, Not(HasSubstr("nan")));
}

// With no search flag, falsify runs the benchmark preset (recorded in
// result.json) and breaks the moderate-rate mutant within 300 simulations.
TEST_F(RunsCliTest, FalsifyDefaultsToTheBenchmarkPreset) {
  const std::string mutant =
      std::string(APVERIFY_SCENARIO_DIR) + "/mutants/ap_plus_moderate_rate.yaml";
  const auto f = Apverify("falsify '" + mutant + "' --budget 300 --out '" +
                          (dir_ / "f").string() + "' --json");
  ASSERT_EQ(f.exit_code, 1) << f.out << f.err;
  const json r = json::parse(f.out);
  EXPECT_TRUE(r.at("falsified").get<bool>());
  EXPECT_LT(r.at("simulations").get<long>(), 300);
  EXPECT_EQ(r.at("preset"), "benchmark");
  EXPECT_EQ(r.at("optimizer"), "neldermead");
  EXPECT_EQ(r.at("search").at("box_margin"), 0.5);
  EXPECT_EQ(r.at("control_points"), 3);
  // Random search is one flag away; an explicit flag overrides the preset.
  const auto g = Apverify("falsify '" + mutant + "' --preset random --control-points 2 "
                          "--budget 2 --plant fast --out '" + (dir_ / "g").string() + "' --json");
  ASSERT_TRUE(g.exit_code == 0 || g.exit_code == 1) << g.err;
  const json q = json::parse(g.out);
  EXPECT_EQ(q.at("preset"), "random");
  EXPECT_EQ(q.at("optimizer"), "random");
  EXPECT_EQ(q.at("control_points"), 2);
  EXPECT_EQ(q.at("search").at("box_margin"), 0.0);
  EXPECT_EQ(Apverify("falsify '" + mutant + "' --preset best").exit_code, 2);
}

// A search whose runs saturate the module's forces says "assumption not met"
// on the console and in result.json, even when no run violated rho.
TEST_F(RunsCliTest, SaturatedSearchSaysAssumptionNotMet) {
  const std::string weak =
      std::string(APVERIFY_SCENARIO_DIR) + "/mutants/ap_plus_weak_actuators.yaml";
  const auto f = Apverify("falsify '" + weak + "' --preset random --budget 3 --plant fast "
                          "--out '" + (dir_ / "w").string() + "'");
  ASSERT_TRUE(f.exit_code == 0 || f.exit_code == 1) << f.err;
  const json r = json::parse(test::ReadFile(dir_ / "w" / "result.json"));
  ASSERT_GT(r.at("saturated_runs").get<long>(), 0);
  EXPECT_EQ(r.at("assumption"), "not met: actuator limits saturated");
  EXPECT_THAT(f.out, HasSubstr("assumption not met"));
}

// Simulations that did not complete (here a 1 ms wall-clock limit) make a
// search inconclusive: falsify and campaign exit 3 with the count, never 0.
TEST_F(RunsCliTest, IncompleteSimulationsExitThree) {
  const std::string control =
      std::string(APVERIFY_SCENARIO_DIR) + "/mutants/ap_plus_control.yaml";
  const auto f = Apverify("falsify '" + control + "' --preset random --budget 2 --max-wall-s "
                          "0.001 --out '" + (dir_ / "f").string() + "'");
  EXPECT_EQ(f.exit_code, 3) << f.out << f.err;
  EXPECT_THAT(f.err, HasSubstr("inconclusive: 2 of 2 simulations did not complete (exit 3)"));
  const auto c = Apverify("campaign '" + control + "' --runs 1 --budget 2 --optimizer random "
                          "--max-wall-s 0.001 --out '" + (dir_ / "c").string() + "'");
  EXPECT_EQ(c.exit_code, 3) << c.out << c.err;
  EXPECT_THAT(c.err, HasSubstr("inconclusive: 2 simulations did not complete (exit 3)"));
}

// replay --json of a fresh counterexample: reproduced, with the independent
// check's figures; the same file repointed at another scenario: stale, exit 1.
TEST_F(RunsCliTest, ReplayReportsStatusAndTheIndependentCheck) {
  const std::string low = std::string(APVERIFY_SCENARIO_DIR) + "/mutants/ap_plus_low_rate.yaml";
  const auto f = Apverify("falsify '" + low + "' --preset random --budget 5 --seed 3 --out '" +
                          (dir_ / "l").string() + "'");
  ASSERT_EQ(f.exit_code, 1) << f.err;
  const fs::path cex = dir_ / "l" / "counterexample.json";
  const auto r = Apverify("replay '" + cex.string() + "' --json");
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j.at("status"), "reproduced");
  EXPECT_EQ(j.at("independent").at("plant"), "eigen-rk-merson");
  EXPECT_LE(j.at("independent").at("rho_difference").get<double>(),
            j.at("tolerance").get<double>());
  EXPECT_EQ(j.at("broken_margin"), j.at("expected_broken_margin"));
  json edited = json::parse(test::ReadFile(cex));
  edited["scenario"]["path"] = std::string(APVERIFY_SCENARIO_DIR) + "/mutants/ap_plus_control.yaml";
  std::ofstream(dir_ / "repointed.json") << edited.dump(2);
  const auto s = Apverify("replay '" + (dir_ / "repointed.json").string() + "'");
  EXPECT_EQ(s.exit_code, 1);
  EXPECT_THAT(s.out, HasSubstr("repointed.json: stale"));
  EXPECT_THAT(s.out, HasSubstr("stale: scenario.control_rate: recorded 10, now 1000"));
}

}  // namespace
}  // namespace apverify::verifier
