// Replay from the source of truth, through the library and the file format:
// a fresh counterexample reproduces on the scenario's own plant 10x finer and
// on the other plant; every kind of tampering with the file, the scenario or
// the robot is caught and the field named.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "analysis/falsification/sampled_data_gate.h"
#include "analysis/falsification/counterexample.h"
#include "analysis/falsification/replay.h"
#include "analysis/falsification/search.h"
#include "analysis/simulation/scenario_yaml.h"
#include "model/description.h"
#include "model/yaml_reader.h"
#include "reports/counterexample_io.h"

namespace apverify::analysis {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using nlohmann::json;

const std::string kMutant =
    std::string(APVERIFY_SCENARIO_DIR) + "/mutants/ap_plus_low_rate.yaml";
constexpr char kVersion[] = "apverify test-version";

std::string Slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

bool AnyHas(const std::vector<std::string>& lines, const std::string& what) {
  for (const std::string& l : lines)
    if (l.find(what) != std::string::npos) return true;
  return false;
}

std::string Joined(const ReplayResult& r) {
  std::string t;
  for (const auto& l : r.stale) t += "stale: " + l + "\n";
  for (const auto& l : r.reasons) t += "reason: " + l + "\n";
  return t;
}

// A private copy of the 10 Hz mutant (1 s of it, every parameter written)
// and of the M545's description, and the counterexample the random search
// finds on it, written as a file.
class ReplayTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("apverify_replay_test_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    fs::copy_file(model::BuiltinRobotPath(), dir_ / "m545.yaml",
                  fs::copy_options::overwrite_existing);
    std::string text = Slurp(kMutant);
    const std::string from = "robot: builtin";
    text.replace(text.find(from), from.size(), "robot: m545.yaml");
    std::ofstream(dir_ / "base.yaml") << text;
    Scenario s = LoadScenario((dir_ / "base.yaml").string());
    s.duration = 1.0;
    std::ofstream(dir_ / "scenario.yaml") << EffectiveScenarioYaml(s, "replay_test");
    Scenario run = LoadScenario((dir_ / "scenario.yaml").string());
    AttachSampledData(&run);  // classified as falsify classifies (replay does the same)
    FalsifierOptions o;
    o.optimizer = Optimizer::kRandom;
    o.budget = 8;
    o.seed = 3;
    const FalsifierResult r = Falsify(run, o);
    ASSERT_TRUE(r.falsified) << "best rho " << r.best.robustness.rho;
    Counterexample c = MakeCounterexample(run, o, r);
    EXPECT_TRUE(c.effective_scenario_yaml.empty()) << "the scenario file defines the run";
    c.version = kVersion;
    reports::WriteCounterexample((dir_ / "found.json").string(), c);
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  static ReplayResult ReplayFile(const fs::path& file) {
    ReplayOptions o;
    o.current_version = kVersion;
    return Replay(reports::ReadCounterexample(file.string()), file.string(), o);
  }
  // found.json with `edit` applied to its JSON, as `name`.
  static fs::path Edited(const std::string& name, const std::function<void(json&)>& edit) {
    json j = json::parse(Slurp(dir_ / "found.json"));
    edit(j);
    const fs::path p = dir_ / name;
    std::ofstream(p) << j.dump(2);
    return p;
  }

  static fs::path dir_;
};
fs::path ReplayTest::dir_;

// Fresh: reproduced on the scenario's plant 10x finer (accuracy and
// max_step) and on the fast plant, which agree on the class, the broken
// margin, rho and the violation time.
TEST_F(ReplayTest, AFreshCounterexampleIsReproduced) {
  const ReplayResult r = ReplayFile(dir_ / "found.json");
  EXPECT_EQ(r.status, ReplayStatus::kReproduced) << Joined(r);
  EXPECT_TRUE(r.reproduced);
  EXPECT_TRUE(r.stale.empty());
  EXPECT_TRUE(r.reasons.empty()) << Joined(r);
  EXPECT_DOUBLE_EQ(r.scenario.integrator.accuracy, 1e-7);  // 10x finer than 1e-6
  EXPECT_DOUBLE_EQ(r.scenario.integrator.max_step, 1e-4);  // and 10x smaller steps
  EXPECT_EQ(r.independent_plant, "eigen-rk-merson");
  EXPECT_TRUE(r.within_joint_ranges);
  EXPECT_LE(r.evaluation.robustness.rho, 0);
  EXPECT_LE(r.independent.robustness.rho, 0);
  EXPECT_EQ(r.evaluation.robustness.broken, r.independent.robustness.broken);
  EXPECT_LE(std::abs(r.evaluation.robustness.rho - r.independent.robustness.rho),
            r.rho_tolerance);
  // accuracy 1e-6 x (1 s / 1 ms) steps = 1e-3.
  EXPECT_DOUBLE_EQ(r.rho_tolerance, 1e-3);
  EXPECT_TRUE(std::isfinite(r.exact_min_distance));
  std::printf("replayed rho %.6f (fast plant %.6f), %s at %.4f s (%.4f s)\n",
              r.evaluation.robustness.rho, r.independent.robustness.rho,
              ToString(r.evaluation.robustness.broken), r.evaluation.robustness.violation_time,
              r.independent.robustness.violation_time);
}

// Repointed at another scenario (the correct AP+ at 1 kHz): stale, naming
// the rate and the scenario file's hash.
TEST_F(ReplayTest, RepointedScenarioIsStale) {
  const fs::path p = Edited("repointed.json", [](json& j) {
    j["scenario"]["path"] = std::string(APVERIFY_SCENARIO_DIR) + "/mutants/ap_plus_control.yaml";
  });
  const ReplayResult r = ReplayFile(p);
  EXPECT_EQ(r.status, ReplayStatus::kStale) << Joined(r);
  EXPECT_TRUE(AnyHas(r.stale, "scenario.control_rate: recorded 10, now 1000")) << Joined(r);
  EXPECT_TRUE(AnyHas(r.stale, "inputs.scenario_hash")) << Joined(r);
  EXPECT_TRUE(AnyHas(r.stale, "scenario.duration")) << Joined(r);
}

// Edited parameters, a forged version, a loosened accuracy: stale, each named.
TEST_F(ReplayTest, EditedRecordedInputsAreStale) {
  struct Case {
    const char* name;
    std::function<void(json&)> edit;
    const char* field;
  };
  const std::vector<Case> cases = {
      {"params.json", [](json& j) { j["scenario"]["params"]["E_A_max"] = 8300.0; },
       "scenario.params"},
      {"version.json", [](json& j) { j["version"] = "apverify 9.9"; }, "version: recorded"},
      {"accuracy.json", [](json& j) { j["scenario"]["integrator_accuracy"] = 1e-2; },
       "scenario.integrator_accuracy: recorded 0.01, now 1e-06"},
  };
  for (const Case& c : cases) {
    const ReplayResult r = ReplayFile(Edited(c.name, c.edit));
    EXPECT_EQ(r.status, ReplayStatus::kStale) << c.name << "\n" << Joined(r);
    EXPECT_TRUE(AnyHas(r.stale, c.field)) << c.name << "\n" << Joined(r);
    EXPECT_FALSE(r.reproduced) << c.name;
  }
}

// A flipped class, edited margins, a forged seed: the inputs are the
// scenario's, the record is not what the run does: not reproduced, each
// field named (and the digest no longer matches).
TEST_F(ReplayTest, EditedRecordIsNotReproduced) {
  struct Case {
    const char* name;
    std::function<void(json&)> edit;
    const char* field;
  };
  const std::vector<Case> cases = {
      {"class.json", [](json& j) { j["expected"]["classification"] = "assumption"; },
       "expected.classification: recorded assumption"},
      {"margins.json",
       [](json& j) {
         j["expected"]["energy_margin"] = j["expected"]["energy_margin"].get<double>() - 0.2;
       },
       "expected.energy_margin"},
      {"seed.json", [](json& j) { j["seed"] = j["seed"].get<uint64_t>() + 1; }, "seed: x is not"},
  };
  for (const Case& c : cases) {
    const ReplayResult r = ReplayFile(Edited(c.name, c.edit));
    EXPECT_EQ(r.status, ReplayStatus::kNotReproduced) << c.name << "\n" << Joined(r);
    EXPECT_TRUE(AnyHas(r.reasons, c.field)) << c.name << "\n" << Joined(r);
    EXPECT_TRUE(AnyHas(r.reasons, "digest")) << c.name << "\n" << Joined(r);
  }
}

// The scenario file or the robot description edited after the
// counterexample was found (a comment is enough): stale, naming which.
TEST_F(ReplayTest, EditedScenarioOrRobotFileIsStale) {
  const std::string scenario = Slurp(dir_ / "scenario.yaml");
  std::ofstream(dir_ / "scenario.yaml", std::ios::app) << "# edited\n";
  ReplayResult r = ReplayFile(dir_ / "found.json");
  EXPECT_EQ(r.status, ReplayStatus::kStale) << Joined(r);
  EXPECT_TRUE(AnyHas(r.stale, "inputs.scenario_hash (the scenario file")) << Joined(r);
  std::ofstream(dir_ / "scenario.yaml") << scenario;  // restored

  const std::string robot = Slurp(dir_ / "m545.yaml");
  std::ofstream(dir_ / "m545.yaml", std::ios::app) << "# edited\n";
  r = ReplayFile(dir_ / "found.json");
  EXPECT_EQ(r.status, ReplayStatus::kStale) << Joined(r);
  EXPECT_TRUE(AnyHas(r.stale, "inputs.robot_hash (the robot description")) << Joined(r);
  std::ofstream(dir_ / "m545.yaml") << robot;
  // Restored to the same bytes: the same inputs, reproduced again.
  EXPECT_EQ(ReplayFile(dir_ / "found.json").status, ReplayStatus::kReproduced);
}

// An input moved outside the unit box, or a start that is not the one x maps
// to: not reproduced, named; a decision vector of the wrong size is an input
// error naming the key.
TEST_F(ReplayTest, TamperedInputsAreCaught) {
  ReplayResult r = ReplayFile(Edited("outside.json", [](json& j) { j["x"][0] = 1.5; }));
  EXPECT_FALSE(r.inputs_within_bounds);
  EXPECT_TRUE(AnyHas(r.reasons, "x: outside the unit box")) << Joined(r);
  r = ReplayFile(Edited("start.json", [](json& j) {
    j["start"]["q"][0] = j["start"]["q"][0].get<double>() + 0.1;
  }));
  EXPECT_FALSE(r.start_matches);
  EXPECT_TRUE(AnyHas(r.reasons, "start: not the start x maps to")) << Joined(r);
  try {
    ReplayFile(Edited("small.json", [](json& j) { j["x"] = json::array({0.5, 0.5, 0.5}); }));
    FAIL() << "a short x was accepted";
  } catch (const model::InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("small.json: key x has 3 entries"));
  }
}

// A recorded control_rate of 0 (continuous) for a sampled scenario used to
// run continuous control silently: the scenario's own rate is what runs, and
// the difference makes the counterexample stale, naming the key.
TEST_F(ReplayTest, ContinuousRateOnASampledScenarioIsStale) {
  const ReplayResult r =
      ReplayFile(Edited("rate0.json", [](json& j) { j["scenario"]["control_rate"] = 0; }));
  EXPECT_EQ(r.status, ReplayStatus::kStale);
  EXPECT_TRUE(AnyHas(r.stale, "scenario.control_rate: recorded 0, now 10")) << Joined(r);
}

}  // namespace
}  // namespace apverify::analysis
