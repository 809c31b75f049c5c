// The falsification commands end to end: falsify, replay and campaign, the
// searched start and reference, keep-going, progress and the actuator scale.
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/support/input_error.h"
#include "tests/support/run_command.h"
#include "tests/verifier/cli_fixture.h"

namespace apverify::verifier {
namespace {

using nlohmann::json;
using ::testing::HasSubstr;
using ::testing::Not;
namespace fs = std::filesystem;

using test::CommandResult;
using test::ReadFile;

// falsify finds the 10 Hz mutant's violation, writes the counterexample, and
// replay reproduces it and certifies d* with the exact tier; campaign runs
// the protocol over a list of scenarios.
TEST_F(CliTest, FalsifyReplayAndCampaign) {
  const std::string mutant = std::string(APVERIFY_SCENARIO_DIR) +
                             "/mutants/ap_plus_low_rate.yaml";
  const fs::path out = dir_ / "fal";
  const CommandResult f = Apverify("falsify '" + mutant + "' --budget 10 --seed 1 --duration 2.5 --out '" +
                                   out.string() + "' --json");
  ASSERT_EQ(f.exit_code, 1) << f.err;  // a violation was found
  const json r = ParseJson(f);
  for (const char* key : {"falsified", "simulations", "best_robustness", "classification",
                          "counterexample"})
    ASSERT_TRUE(r.contains(key)) << key;
  EXPECT_TRUE(r.at("falsified").get<bool>());
  // At 10 Hz the sampled-data bound fails (it passes from 960 Hz): outside
  // the guarantee's preconditions.
  EXPECT_EQ(r.at("classification"), "precondition");
  EXPECT_LE(r.at("best_robustness").get<double>(), 0.0);

  const CommandResult rep = Apverify("replay '" + (out / "counterexample.json").string() + "' --json");
  ASSERT_EQ(rep.exit_code, 0) << rep.err;
  const json p = ParseJson(rep);
  EXPECT_TRUE(p.at("reproduced").get<bool>());
  EXPECT_NEAR(p.at("robustness").get<double>(), r.at("best_robustness").get<double>(), 0.01);
  EXPECT_GE(p.at("exact_min_distance").get<double>(), 0.0);
  EXPECT_EQ(p.at("classification"), "precondition");

  const fs::path list = dir_ / "suite.txt";
  std::ofstream(list) << "# one mutant\n" << mutant << "\n";
  const fs::path camp = dir_ / "camp";
  // An earlier campaign's counterexamples must not survive this one.
  fs::create_directories(camp / "old_scenario");
  fs::create_directories(camp / "ap_plus_low_rate");
  std::ofstream(camp / "old_scenario" / "run7_counterexample.json") << "{}";
  std::ofstream(camp / "ap_plus_low_rate" / "run9_counterexample.json") << "{}";
  std::ofstream(camp / "notes.txt") << "the user's own file";
  const CommandResult c = Apverify("campaign '" + list.string() + "' --runs 2 --budget 10 --duration 2.5 --out '" +
                                   camp.string() + "'");
  ASSERT_EQ(c.exit_code, 0) << c.err;
  EXPECT_FALSE(fs::exists(camp / "old_scenario"));
  EXPECT_FALSE(fs::exists(camp / "ap_plus_low_rate" / "run9_counterexample.json"));
  EXPECT_TRUE(fs::exists(camp / "ap_plus_low_rate" / "run0_counterexample.json"));
  EXPECT_TRUE(fs::exists(camp / "notes.txt"));
  // No NaN or infinity as a number in the table (an empty field instead).
  const std::string csv = ReadFile(camp / "campaign.csv");
  for (const char* word : {"nan", "inf", "NaN", "Inf"})
    EXPECT_THAT(csv, Not(HasSubstr(word))) << csv;
  const json sj = json::parse(ReadFile(camp / "summary.json"));
  const json& m = sj.at("scenarios").at("ap_plus_low_rate");
  EXPECT_DOUBLE_EQ(m.at("falsification_rate").get<double>(), 1.0);
  for (const char* key : {"mean_simulations", "median_simulations", "wall_time_s"})
    EXPECT_TRUE(m.contains(key)) << key;
  EXPECT_TRUE(fs::exists(camp / "campaign.csv"));
  EXPECT_EQ(Apverify("campaign '" + (dir_ / "nothing.txt").string() + "'").exit_code, 2);
}

// falsify also searches the start (inside the safe start set) and the
// reference of a closed-loop controller: the 10 Hz mutant is broken from a
// searched start on the fast plant, the counterexample records that start
// and replays with it on Simbody, and a tampered start does not replay; a
// reference search on task_pd runs the controller closed loop; a reference
// search on a torque schedule, or a start search under AP, is bad input
// (exit 2) naming the file and the rule, and writes nothing.
TEST_F(CliTest, FalsifySearchesStartAndReference) {
  const std::string dir = APVERIFY_SCENARIO_DIR;
  const fs::path out = dir_ / "start";
  const CommandResult f =
      Apverify("falsify '" + dir + "/mutants/ap_plus_low_rate.yaml' --search-start --budget 10 "
               "--duration 1.5 --control-points 2 --seed 4 --plant fast --out '" + out.string() +
               "' --json");
  ASSERT_EQ(f.exit_code, 1) << f.err;
  const json r = ParseJson(f);
  EXPECT_TRUE(r.at("search").at("search_start").get<bool>());
  const json cex = json::parse(ReadFile(out / "counterexample.json"));
  EXPECT_TRUE(cex.at("search_space").at("search_start").get<bool>());
  ASSERT_EQ(cex.at("start").at("q").size(), 5u);
  EXPECT_EQ(cex.at("x").size(), 2u * 5 + 2 * 5 + 1);
  const CommandResult rep =
      Apverify("replay '" + (out / "counterexample.json").string() + "' --json");
  ASSERT_EQ(rep.exit_code, 0) << rep.err;
  const json p = ParseJson(rep);
  EXPECT_TRUE(p.at("reproduced").get<bool>());
  EXPECT_TRUE(p.at("start_in_safe_set").get<bool>());
  EXPECT_TRUE(p.at("start_matches").get<bool>());
  EXPECT_EQ(p.at("plant"), "rk-merson");
  EXPECT_EQ(p.at("searched_plant"), "eigen-rk-merson");
  json tampered = cex;
  tampered["start"]["q"][1] = tampered["start"]["q"][1].get<double>() + 0.05;
  const fs::path bad_cex = dir_ / "tampered.json";
  std::ofstream(bad_cex) << tampered.dump(2);
  const CommandResult t = Apverify("replay '" + bad_cex.string() + "' --json");
  EXPECT_EQ(t.exit_code, 1) << t.err;
  const json tj = ParseJson(t);
  EXPECT_FALSE(tj.at("reproduced").get<bool>());
  EXPECT_FALSE(tj.at("start_matches").get<bool>());

  const fs::path ref = dir_ / "ref";
  const CommandResult g =
      Apverify("falsify '" + dir + "/m545_task_pd.yaml' --search-reference --reference-radius "
               "0.3 --budget 2 --duration 1 --out '" + ref.string() + "' --json");
  ASSERT_EQ(g.exit_code, 0) << g.err;
  const json rr = ParseJson(g);
  EXPECT_TRUE(rr.at("search").at("search_reference").get<bool>());
  EXPECT_EQ(rr.at("simulations"), 2);

  const fs::path bad = dir_ / "bad";
  const CommandResult b = Apverify("falsify '" + dir + "/m545_torque_schedule.yaml' "
                                   "--search-reference --budget 2 --out '" + bad.string() + "'");
  EXPECT_EQ(b.exit_code, 2);
  EXPECT_THAT(b.err, testing::HasSubstr("m545_torque_schedule.yaml"));
  EXPECT_THAT(b.err, testing::HasSubstr("task_pd or joint_pd"));
  EXPECT_FALSE(fs::exists(bad));
  const CommandResult a = Apverify("falsify '" + dir + "/mutants/ap_baseline.yaml' "
                                   "--search-start --budget 2 --out '" + bad.string() + "'");
  EXPECT_EQ(a.exit_code, 2);
  EXPECT_THAT(a.err, testing::HasSubstr("ap_baseline.yaml"));
  EXPECT_THAT(a.err, testing::HasSubstr("needs method ap+"));
  EXPECT_FALSE(fs::exists(bad));
}

// falsify --keep-going spends the budget and reports every violation and the
// bound; progress goes to a non-terminal stderr as plain lines; campaign
// takes one scenario file and the NLopt options; a bad actuator_scale exits
// 2 naming the file, the key, the value and the rule.
TEST_F(CliTest, FalsifyKeepGoingProgressAndActuatorScale) {
  const std::string mutant = std::string(APVERIFY_SCENARIO_DIR) + "/mutants/ap_plus_low_rate.yaml";
  const fs::path out = dir_ / "keep";
  const CommandResult f = Apverify("falsify '" + mutant + "' --budget 3 --seed 4 --keep-going --preset random --out '" +
                                   out.string() + "' --json");
  ASSERT_EQ(f.exit_code, 1) << f.err;
  const json r = ParseJson(f);
  EXPECT_EQ(r.at("simulations").get<long>(), 3);
  EXPECT_GE(r.at("violations").get<long>(), 1);
  EXPECT_GE(r.at("first_violation_simulations").get<long>(), 1);
  EXPECT_TRUE(r.at("clopper_pearson_upper_95").is_number());
  EXPECT_TRUE(r.at("keep_going").get<bool>());
  EXPECT_THAT(f.err, HasSubstr("falsifying 3/3 simulations, best rho = "));
  EXPECT_THAT(f.err, HasSubstr("s left"));

  const fs::path camp = dir_ / "camp1";
  const CommandResult c = Apverify("campaign '" + mutant +
                                   "' --runs 1 --budget 3 --optimizer neldermead --init-samples 2 "
                                   "--restart-after 5 --control-points 2 --out '" + camp.string() + "'");
  ASSERT_EQ(c.exit_code, 0) << c.err;
  const json sj = json::parse(ReadFile(camp / "summary.json"));
  EXPECT_EQ(sj.at("protocol").at("init_samples").get<long>(), 2);
  EXPECT_DOUBLE_EQ(sj.at("scenarios").at("ap_plus_low_rate").at("falsification_rate").get<double>(),
                   1.0);
  EXPECT_THAT(c.err, HasSubstr("campaign: ap_plus_low_rate run 1/1: falsified"));

  std::ifstream in(mutant);
  std::stringstream text;
  text << in.rdbuf();
  std::string yaml = text.str();
  const std::string key = "trace_rate: 100         # [Hz]\n";
  ASSERT_NE(yaml.find(key), std::string::npos);
  yaml.replace(yaml.find(key), key.size(), key + "actuator_scale: -0.5\n");
  const fs::path bad = dir_ / "bad_scale.yaml";
  std::ofstream(bad) << yaml;
  const CommandResult b = Apverify("falsify '" + bad.string() + "' --budget 1 --out '" +
                                   (dir_ / "bad").string() + "'");
  EXPECT_EQ(b.exit_code, 2) << b.err;
  EXPECT_THAT(b.err, HasSubstr("bad_scale.yaml:"));
  EXPECT_THAT(b.err, HasSubstr("actuator_scale = -0.5; must be > 0"));
}

// Hostile inputs through the command line (issue 15), each rebuilt from the
// report: exit 2 with a message naming the file and the key or the limit,
// within a second (kRejectWithinS), never a crash or a hang.

}  // namespace
}  // namespace apverify::verifier
