// The evidence's verdict rule and its JSON, JUnit and HTML renderings.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "reports/evidence.h"
#include "reports/html.h"
#include "tests/support/evidence_fixture.h"

namespace apverify::reports {
namespace {

using analysis::DecideVerdict;
using analysis::Evidence;
using analysis::FalsificationEvidence;
using analysis::InvariantResult;
using analysis::Optimizer;
using analysis::RunEvidence;
using analysis::Verdict;
using ::testing::HasSubstr;
using ::testing::Not;

// Each rate claim says what the search showed and nothing more: a violation
// with its class, rho, the run that found it and the effort; no violation
// with the effort spent ("R runs x N simulations"), and the 95 % bound only
// where uniform samples were drawn; a violation that did not replay leaves
// the rate unresolved; the self-check's finding says the first search missed
// it; never "safe".
TEST(RateClaims, WordingMatchesTheEvidence) {
  analysis::RateEvidence hit;
  hit.rate = 100;
  hit.falsified = true;
  hit.runs = 2;  // run 1 decided
  hit.runs_planned = 4;
  hit.budget = 300;
  hit.simulations = 305;
  hit.best_rho = -0.0396;
  hit.classification = analysis::Violation::kGuarantee;
  EXPECT_EQ(RateClaim(hit),
            "violation found at 100 Hz (guarantee, rho -0.0396) after 305 simulations (run 1 of "
            "up to 4 runs x 300 simulations; its replay reproduces it)");
  analysis::RateEvidence none;
  none.rate = 1000;
  none.runs = none.runs_planned = 4;
  none.budget = 300;
  none.simulations = 1200;
  none.best_rho = 0.1555;
  EXPECT_EQ(RateClaim(none),
            "no violation found at 1000 Hz in 4 runs x 300 simulations (1200 simulations, best "
            "rho 0.1555)");
  none.uniform_samples = 60;
  none.violation_probability_upper = 0.0487;
  EXPECT_THAT(RateClaim(none), HasSubstr("; 95 % bound on the violation probability of a uniform "
                                         "input: 0.0487 (60 uniform samples)"));
  analysis::RateEvidence odd = none;
  odd.rate = 500;
  odd.disagreements = {"run 0 (seed 7): searched rho -0.05 ..."};
  EXPECT_TRUE(odd.unresolved());
  EXPECT_FALSE(odd.clean());
  EXPECT_EQ(RateClaim(odd),
            "unresolved at 500 Hz: 1 violation(s) in 4 runs x 300 simulations that their replay "
            "does not reproduce (numerical disagreement), none that it does");
  Evidence e;
  test::GivePassingPrecondition(&e);
  EXPECT_EQ(RateBoundaryClaim(e), "no control-rate search was run");
  e.rate_sweep = {hit, none};
  e.fastest_falsified_rate = 100;
  e.slowest_unfalsified_rate = 1000;
  EXPECT_THAT(RateBoundaryClaim(e), HasSubstr("none found at 1000 Hz (4 runs x 300 simulations) "
                                              "nor at any faster rate searched"));
  EXPECT_THAT(RateBoundaryClaim(e), HasSubstr("lies in (100, 1000] Hz"));
  EXPECT_THAT(RateBoundaryClaim(e), HasSubstr("not a proof of safety"));
  // The self-check at the slowest clean rate: its effort beside the first's.
  analysis::RateEvidence check = none;
  check.self_check = true;
  check.runs = check.runs_planned = 16;
  e.rate_sweep.push_back(check);
  EXPECT_THAT(RateBoundaryClaim(e),
              HasSubstr("(4 runs x 300 simulations and 16 runs x 300 simulations of the "
                        "self-check (fresh seeds))"));
  e.rate_sweep.pop_back();
  e.fastest_falsified_rate = NAN;
  EXPECT_THAT(RateBoundaryClaim(e), HasSubstr("no violation found at any rate searched (100 to "
                                              "1000 Hz"));
  e.fastest_falsified_rate = 1000;
  e.slowest_unfalsified_rate = NAN;
  EXPECT_THAT(RateBoundaryClaim(e),
              HasSubstr("a violation (or an unresolved search) at the fastest rate searched "
                        "(1000 Hz)"));
  // A violation the self-check found: the first search missed it.
  analysis::RateEvidence missed = hit;
  missed.rate = 200;
  missed.self_check = true;
  missed.runs_planned = 16;
  EXPECT_THAT(RateClaim(missed), HasSubstr("of the self-check (fresh seeds, twice the runs)"));
  EXPECT_THAT(RateClaim(missed), HasSubstr(": the first search missed it"));
  e.rate_sweep = {hit, missed, none};
  e.fastest_falsified_rate = 200;
  e.slowest_unfalsified_rate = 1000;
  EXPECT_THAT(RateBoundaryClaim(e), HasSubstr("the self-check found violations the first search "
                                              "missed at 200 Hz and the boundary moved"));
  // Below a rate with a violation, a rate whose search found none is no
  // better: one story per report.
  auto slow = none;
  slow.rate = 50;
  EXPECT_THAT(RateClaim(slow, 100), HasSubstr("no violation found at 50 Hz"));
  EXPECT_THAT(RateClaim(slow, 100),
              HasSubstr("but a violation was found at 100 Hz, a faster rate: this slower rate "
                        "counts as violated"));
  EXPECT_EQ(RateClaim(none, 100), RateClaim(none));  // faster than the violation: as it is
  for (const std::string& t : {RateClaim(hit), RateClaim(none), RateBoundaryClaim(e)})
    EXPECT_THAT(t, Not(HasSubstr("safe rate"))) << t;
}

// The boundary's two ends from the evidence: the fastest rate with a
// violation that replays, and the slowest rate at which and above which
// every search was clean (an unresolved or violated entry at a rate, the
// self-check's included, makes it not clean).
TEST(RateClaims, BoundaryEndsFollowEveryEntryOfARate) {
  const auto at = [](double rate, bool falsified) {
    analysis::RateEvidence r;
    r.rate = rate;
    r.falsified = falsified;
    return r;
  };
  std::vector<analysis::RateEvidence> v = {at(50, true), at(100, false), at(200, false),
                                           at(400, false)};
  EXPECT_EQ(analysis::FastestViolatedRate(v), 50);
  EXPECT_EQ(analysis::SlowestCleanRate(v), 100);
  v.push_back(at(100, true));  // the self-check at 100 Hz found one
  EXPECT_EQ(analysis::FastestViolatedRate(v), 100);
  EXPECT_EQ(analysis::SlowestCleanRate(v), 200);
  analysis::RateEvidence odd = at(400, false);
  odd.disagreements = {"run 3: ..."};
  v.push_back(odd);  // 400 Hz unresolved: nothing below it counts as clean
  EXPECT_EQ(analysis::FastestViolatedRate(v), 100);
  EXPECT_TRUE(std::isnan(analysis::SlowestCleanRate(v)));
  EXPECT_TRUE(std::isnan(analysis::FastestViolatedRate({at(10, false)})));
}

TEST(Base64, Rfc4648TestVectors) {
  EXPECT_EQ(Base64(""), "");
  EXPECT_EQ(Base64("f"), "Zg==");
  EXPECT_EQ(Base64("fo"), "Zm8=");
  EXPECT_EQ(Base64("foo"), "Zm9v");
  EXPECT_EQ(Base64("foob"), "Zm9vYg==");
  EXPECT_EQ(Base64("fooba"), "Zm9vYmE=");
  EXPECT_EQ(Base64("foobar"), "Zm9vYmFy");
  EXPECT_EQ(Base64(std::string("\xff\x00\x80", 3)), "/wCA");
}

TEST(EscapeXml, EscapesMarkup) {
  EXPECT_EQ(EscapeXml("a<b & \"c\" 'd'>"), "a&lt;b &amp; &quot;c&quot; &#39;d&#39;&gt;");
  EXPECT_EQ(EscapeXml(std::string("x\x01y\tz\n", 6)), "x?y\tz\n");  // XML 1.0 has no \x01
}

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

TEST(EvidenceToJUnit, OneCasePerInvariantAndComparisonFailuresSkipped) {
  Evidence e;
  test::GivePassingPrecondition(&e);
  e.floor = analysis::EvidenceFloor{0, 0, 0, 0};  // a hand-made evidence: no floor
  e.command = "check";
  e.config_name = "cfg<1>";
  e.runs = {MakeRun("a", true, Verdict::kPass), MakeRun("ap", false, Verdict::kFail),
            MakeRun("b", true, Verdict::kFail)};
  FalsificationEvidence f;
  f.scenario = "s";
  f.optimizer = Optimizer::kRandom;
  e.falsification = {f};
  DecideVerdict(&e);
  const std::string x = EvidenceToJUnit(e);
  // 1 precondition + 3 runs x (1 invariant + exact + the distance bound, not
  // computed here: skipped) + 1 falsification run + the claims: the
  // sampled-data precondition, the 2 deciding runs' distance bounds (not
  // shown: skipped) and the falsification's.
  EXPECT_THAT(x, HasSubstr("<testsuites name=\"apverify check cfg&lt;1&gt;\" tests=\"15\" "
                           "failures=\"1\" skipped=\"6\""));
  EXPECT_THAT(x, HasSubstr("name=\"sampled_data_precondition\" time=\"0.000\">\n      "
                           "<system-out>proved under S1 (checked), S3 (checked), S4 (assumed): AP+ "
                           "keeps E_A &lt; V_c_hat"));
  EXPECT_THAT(x, HasSubstr("classname=\"apverify.scenario.b\" name=\"energy_bound\""));
  EXPECT_THAT(x, HasSubstr("<skipped message=\"comparison run"));
  EXPECT_THAT(x, HasSubstr("<failure message=\"max E_A = 9000 J\">"));
}

// The distance claim says what the bound showed and nothing more: the
// continuous-time words only where the bound is positive, "sampled only"
// where it is inconclusive (with where) or not computed, a violation where a
// sample has d* <= 0; the JUnit case, the verdict and not_shown agree.
TEST(DistanceClaim, WordingMatchesTheBoundsEvidence) {
  using analysis::DistanceBoundStatus;
  RunEvidence r = MakeRun("a", true, Verdict::kPass);
  r.duration = 2;
  r.control_rate = 1000;
  r.min_distance = r.sampled_min_distance = 0.25;
  r.bound_intervals = 2000;
  r.bound_refine_budget = 50;

  r.distance_bound_status = DistanceBoundStatus::kPositive;
  r.distance_bound = 0.125;
  EXPECT_TRUE(DistanceBounded(r));
  EXPECT_THAT(DistanceClaim(r), HasSubstr("d* >= 0.125 m over [0, 2] s (continuous-time bound"));
  EXPECT_THAT(DistanceClaim(r), HasSubstr("sampled minimum 0.25 m; from the 2000 intervals' ends "
                                          "alone)"));
  r.bound_refined_intervals = 3;
  r.bound_refine_samples = 40;
  EXPECT_THAT(DistanceClaim(r), HasSubstr("3 of 2000 intervals refined along the re-integrated "
                                          "trajectory with 40 d* samples"));
  r.bound_refined_intervals = 0;
  r.bound_refine_samples = 0;
  // A breach of the acceleration assumption where it was used leaves the
  // bound inconclusive (distance_bound.cc), said in the claim and listed as
  // not shown.
  r.distance_bound_status = DistanceBoundStatus::kInconclusive;
  r.bound_assumed_intervals = 3;
  r.bound_a3_checks = 50;
  r.bound_a3_breaches = 2;
  EXPECT_THAT(DistanceClaim(r), HasSubstr("inconclusive: its acceleration assumption A3 failed at "
                                          "2 of 50 checks where it was used"));
  {
    Evidence a3;
    a3.floor = analysis::EvidenceFloor{0, 0, 0, 0};
    a3.runs = {r};
    DecideVerdict(&a3);
    ASSERT_EQ(a3.not_shown.size(), 2u);
    EXPECT_THAT(a3.not_shown[0], HasSubstr("assumption A3 failed at 2 of 50 checks in the 3 "
                                           "interval(s) that rest on it"));
    EXPECT_THAT(a3.not_shown[1], HasSubstr("sampled only"));
  }
  r.distance_bound_status = DistanceBoundStatus::kPositive;
  r.bound_assumed_intervals = 0;
  r.bound_a3_checks = r.bound_a3_breaches = 0;
  Evidence e;
  test::GivePassingPrecondition(&e);
  e.floor = analysis::EvidenceFloor{0, 0, 0, 0};
  e.runs = {r};
  DecideVerdict(&e);
  EXPECT_TRUE(e.pass);
  EXPECT_TRUE(e.not_shown.empty());
  std::string x = EvidenceToJUnit(e);
  EXPECT_THAT(x, HasSubstr("name=\"continuous_distance_bound\" time=\"0.000\">\n      "
                           "<system-out>d* &gt;= 0.125 m over [0, 2] s (continuous-time bound"));

  r.distance_bound_status = DistanceBoundStatus::kInconclusive;
  r.distance_bound = -0.01;
  r.bound_inconclusive_intervals = 1;
  r.bound_inconclusive_from = 1;
  r.bound_inconclusive_to = 1.001;
  r.bound_refine_samples = 50;
  EXPECT_FALSE(DistanceBounded(r));
  EXPECT_THAT(DistanceClaim(r), HasSubstr("sampled only: d* >= 0.25 m at the samples"));
  EXPECT_THAT(DistanceClaim(r), HasSubstr("inconclusive in 1 interval(s), first [1, 1.001] s, "
                                          "after 50 of 50 refinement samples"));
  EXPECT_THAT(DistanceClaim(r), Not(HasSubstr("continuous-time bound;")));
  e.runs = {r};
  DecideVerdict(&e);
  EXPECT_TRUE(e.pass);  // not shown, not a failure
  ASSERT_EQ(e.not_shown.size(), 1u);
  EXPECT_THAT(e.not_shown[0], HasSubstr("sampled only"));
  EXPECT_THAT(e.not_shown[0], HasSubstr("first [1, 1.001] s"));
  x = EvidenceToJUnit(e);
  EXPECT_THAT(x, HasSubstr("name=\"continuous_distance_bound\" time=\"0.000\">\n      "
                           "<skipped message=\"sampled only"));

  r.distance_bound_status = DistanceBoundStatus::kNotComputed;
  r.distance_bound = NAN;
  r.control_rate = 0;
  EXPECT_THAT(DistanceClaim(r), HasSubstr("sampled only: d* >= 0.25 m at the samples (no "
                                          "continuous-time bound: continuous control"));

  r.distance_bound_status = DistanceBoundStatus::kViolation;
  r.sampled_min_distance = -0.002;
  r.bound_violation_time = 1.0005;
  EXPECT_THAT(DistanceClaim(r), HasSubstr("violation: d* = -0.002 m <= 0 at t = 1.0005 s "
                                          "(between the ticks, a sample of the refinement)"));
  r.collided = true;
  EXPECT_THAT(DistanceClaim(r), HasSubstr("(at a control tick)"));
  r.collided = false;
  e.runs = {r};
  DecideVerdict(&e);
  EXPECT_FALSE(e.pass);
  ASSERT_EQ(e.reasons.size(), 1u);
  EXPECT_THAT(e.reasons[0], HasSubstr("d* = -0.002 m <= 0 at t = 1.0005 s"));
  x = EvidenceToJUnit(e);
  EXPECT_THAT(x, HasSubstr("<failure message=\"violation: d* = -0.002 m"));
  const nlohmann::json j = EvidenceToJson(e, CurrentProvenance());
  EXPECT_EQ(j["runs"][0]["distance_bound"]["status"], "violation");
  EXPECT_EQ(j["runs"][0]["distance_bound"]["claim"], DistanceClaim(r));
}

TEST(EvidenceToHtml, SelfContainedWithVerdictAndEmbeddedFigures) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "apverify_html_test";
  std::filesystem::create_directories(dir / "figures");
  std::ofstream(dir / "figures" / "a.png", std::ios::binary) << "foobar";
  Evidence e;
  test::GivePassingPrecondition(&e);
  e.floor = analysis::EvidenceFloor{0, 0, 0, 0};  // a hand-made evidence: no floor
  e.command = "certify";
  e.config_name = "m545 <test>";
  e.runs = {MakeRun("a", true, Verdict::kPass)};
  e.figures = {{"figures/a.png", "a figure"}, {"figures/missing.png", "gone"}};
  DecideVerdict(&e);
  const std::string h = EvidenceToHtml(e, CurrentProvenance(), dir.string());
  EXPECT_THAT(h, HasSubstr("data-verdict=\"pass\""));
  EXPECT_THAT(h, HasSubstr("m545 &lt;test&gt;"));
  EXPECT_THAT(h, HasSubstr("src=\"data:image/png;base64,Zm9vYmFy\""));
  EXPECT_THAT(h, HasSubstr("figure figures/missing.png is missing"));
  EXPECT_THAT(h, Not(HasSubstr("src=\"http")));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace apverify::reports
