// The verdict rule of a certification: what fails it and what does not.
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "analysis/certification/evidence.h"

namespace apverify::analysis {
namespace {

using ::testing::HasSubstr;

RunEvidence MakeRun(const std::string& name, bool counts, Verdict energy) {
  RunEvidence r;
  r.group = "scenario";
  r.name = name;
  r.counts = counts;
  InvariantResult i;
  i.id = "energy_bound";
  i.verdict = energy;
  i.detail = "max E_A = 9000 J";
  r.invariants = {i};
  r.exact.verdict = Verdict::kPass;
  return r;
}

TEST(DecideVerdict, ComparisonRunsDoNotDecideButCountedRunsAndViolationsDo) {
  Evidence e;
  e.runs = {MakeRun("a", true, Verdict::kPass), MakeRun("ap baseline", false, Verdict::kFail)};
  DecideVerdict(&e);
  EXPECT_TRUE(e.pass);

  e.runs.push_back(MakeRun("b", true, Verdict::kFail));
  DecideVerdict(&e);
  EXPECT_FALSE(e.pass);
  ASSERT_EQ(e.reasons.size(), 1u);
  EXPECT_THAT(e.reasons[0], HasSubstr("scenario b: energy_bound violated: max E_A = 9000 J"));

  e.runs.pop_back();
  FalsificationEvidence f;
  f.scenario = "s";
  f.optimizer = Optimizer::kCrs2;
  f.falsified = true;
  f.classification = Violation::kAssumption;
  f.replay_command = "apverify replay x.json";
  e.falsification = {f};
  e.warnings = {{ParamWarning::Kind::kUnsafe, "E_A_max", "UNSAFE: E_A_max >= V_c_hat"}};
  DecideVerdict(&e);
  EXPECT_FALSE(e.pass);
  ASSERT_EQ(e.reasons.size(), 2u);
  EXPECT_THAT(e.reasons[0], HasSubstr("parameters: UNSAFE"));
  EXPECT_THAT(e.reasons[1], HasSubstr("assumption violation"));
  EXPECT_THAT(e.reasons[1], HasSubstr("replay: apverify replay x.json"));
}

TEST(DecideVerdict, AblationNotesDoNotFailButIncompleteSimulationsDo) {
  Evidence e;
  e.runs = {MakeRun("a", true, Verdict::kPass)};
  e.warnings = {{ParamWarning::Kind::kAblation, "hold_omega_one",
                 "ABLATION: ApPlusParams.hold_omega_one = true"}};
  DecideVerdict(&e);
  EXPECT_TRUE(e.pass);
  FalsificationEvidence f;
  f.scenario = "s";
  f.optimizer = Optimizer::kRandom;
  f.numerical_failures = 2;
  e.falsification = {f};
  DecideVerdict(&e);
  EXPECT_FALSE(e.pass);
  ASSERT_EQ(e.reasons.size(), 1u);
  EXPECT_THAT(e.reasons[0], HasSubstr("2 simulations did not complete"));
  EXPECT_THAT(e.reasons[0], HasSubstr("inconclusive"));
}

}  // namespace
}  // namespace apverify::analysis
