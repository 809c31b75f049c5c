// The verdict rule of a certification: what fails it and what does not.
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "analysis/certification/evidence.h"
#include "tests/support/evidence_fixture.h"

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
  test::GivePassingPrecondition(&e);
  e.floor = EvidenceFloor{0, 0, 0, 0};  // the invariants alone decide here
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
  test::GivePassingPrecondition(&e);
  e.floor = EvidenceFloor{0, 0, 0, 0};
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

// A PASS needs a floor of evidence: 2 falsification simulations over 0.5 s,
// one control point and a 1 s suite is below every default (100, 1 s, 2,
// 5 s); a config may lower the floor, and the evidence then says so.
TEST(DecideVerdict, BelowTheEvidenceFloorIsInsufficient) {
  Evidence e;
  test::GivePassingPrecondition(&e);
  RunEvidence run = MakeRun("a", true, Verdict::kPass);
  run.duration = 1;
  e.runs = {run};
  FalsificationEvidence f;
  f.scenario = "s";
  f.simulations = 2;
  f.duration = 0.5;
  e.falsification = {f};
  e.control_points = 1;
  DecideVerdict(&e);
  EXPECT_FALSE(e.pass);
  ASSERT_EQ(e.reasons.size(), 4u);
  EXPECT_THAT(e.reasons[0], HasSubstr("insufficient evidence: falsification of s over 0.5 s; "
                                      "the floor is 1 s"));
  EXPECT_THAT(e.reasons[1], HasSubstr("made 2 simulations; the floor is 100"));
  EXPECT_THAT(e.reasons[2], HasSubstr("1 control point(s) per dof; the floor is 2"));
  EXPECT_THAT(e.reasons[3], HasSubstr("suite simulated 1 s; the floor is 5 s"));
  e.floor = EvidenceFloor{2, 0.5, 1, 1, true};
  DecideVerdict(&e);
  EXPECT_TRUE(e.pass);
  ASSERT_EQ(e.not_shown.size(), 1u);
  EXPECT_THAT(e.not_shown[0], HasSubstr("a PASS is a smoke test, not a certification"));
  // A violation is conclusive whatever the amount: the floor adds nothing.
  e.floor = EvidenceFloor{};
  e.falsification[0].falsified = true;
  DecideVerdict(&e);
  ASSERT_EQ(e.reasons.size(), 1u);
  EXPECT_THAT(e.reasons[0], HasSubstr("violation"));
}

}  // namespace
}  // namespace apverify::analysis
