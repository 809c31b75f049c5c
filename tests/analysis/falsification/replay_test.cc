// Replay through the library: a counterexample found by the falsifier
// replays on its scenario's own plant at 10x tighter accuracy; a tampered
// input, start or size is caught.
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "analysis/falsification/counterexample.h"
#include "analysis/falsification/replay.h"
#include "analysis/falsification/search.h"
#include "model/yaml_reader.h"

namespace apverify::analysis {
namespace {

using ::testing::HasSubstr;

const std::string kMutant =
    std::string(APVERIFY_SCENARIO_DIR) + "/mutants/ap_plus_low_rate.yaml";

// The 10 Hz mutant's first violation, on 1 s of the horizon.
Counterexample Found() {
  const Scenario s = LoadScenario(kMutant);
  FalsifierOptions o;
  o.budget = 8;
  o.seed = 3;
  o.duration = 1.0;
  const Scenario run = SearchScenario(s, o);
  const FalsifierResult r = Falsify(run, o);
  EXPECT_TRUE(r.falsified) << "best rho " << r.best.robustness.rho;
  Counterexample c = MakeCounterexample(run, o, r);
  c.scenario_path = kMutant;
  return c;
}

// A fresh counterexample replays: the same sign of rho within the
// tolerance, its inputs within the box, the exact tier's d* positive where
// the violation is of the energy bound.
TEST(Replay, AFoundCounterexampleIsReproduced) {
  const Counterexample c = Found();
  const ReplayResult r = Replay(c, "found.json");
  EXPECT_TRUE(r.reproduced);
  EXPECT_TRUE(r.inputs_within_bounds);
  EXPECT_TRUE(r.start_in_safe_set);
  EXPECT_TRUE(r.params_match);
  EXPECT_TRUE(r.within_joint_ranges);
  EXPECT_LE(r.evaluation.max_range_excursion, model::kJointRangeTolerance);
  EXPECT_LE(r.evaluation.robustness.rho, 0);
  EXPECT_NEAR(r.evaluation.robustness.rho, c.expected_rho, 0.01);
  EXPECT_DOUBLE_EQ(r.scenario.integrator.accuracy, 1e-7);  // 10x tighter than 1e-6
  EXPECT_TRUE(std::isfinite(r.exact_min_distance));
}

// An input moved outside the unit box, or a torque that is not the one x
// maps to, is not reproduced.
TEST(Replay, TamperedInputsAreCaught) {
  Counterexample c = Found();
  Counterexample outside = c;
  outside.x[0] = 1.5;
  EXPECT_FALSE(Replay(outside, "outside.json").inputs_within_bounds);
  Counterexample torque = c;
  torque.torques[0][1] += 1000;
  const ReplayResult r = Replay(torque, "torque.json");
  EXPECT_FALSE(r.inputs_within_bounds);
  EXPECT_FALSE(r.reproduced);
}

// A recorded start that is not the one x maps to is named; a decision
// vector of the wrong size is an input error naming the key.
TEST(Replay, WrongStartOrSizeIsNamed) {
  Counterexample c = Found();
  c.q0 = c.q0.array() + 0.1;
  const ReplayResult r = Replay(c, "start.json");
  EXPECT_FALSE(r.start_matches);
  EXPECT_FALSE(r.reproduced);
  Counterexample small = Found();
  small.x.conservativeResize(3);
  try {
    Replay(small, "small.json");
    FAIL() << "a short x was accepted";
  } catch (const model::InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("small.json: key x has 3 entries"));
  }
}

// A recorded control_rate of 0 (continuous) on a scenario whose control is
// sampled ran continuous control silently: it is refused, naming the key.
TEST(Replay, ContinuousRateOnASampledScenarioIsRefused) {
  Counterexample c;
  c.scenario_path = kMutant;
  c.duration = 1;
  c.control_rate = 0;
  c.integrator_accuracy = 1e-6;
  try {
    Replay(c, "cex.json");
    FAIL() << "replayed";
  } catch (const model::InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("cex.json: key scenario.control_rate = 0"));
    EXPECT_THAT(e.what(), HasSubstr("not continuous"));
  }
}

}  // namespace
}  // namespace apverify::analysis
