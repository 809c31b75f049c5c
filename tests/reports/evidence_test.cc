// The evidence's verdict rule and its JSON, JUnit and HTML renderings.
#include <filesystem>
#include <fstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "reports/evidence.h"
#include "reports/html.h"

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
// with its class and rho; no violation with the simulations spent, and the
// 95 % bound only where uniform samples were drawn; never "safe".
TEST(RateClaims, WordingMatchesTheEvidence) {
  analysis::RateEvidence hit;
  hit.rate = 100;
  hit.falsified = true;
  hit.simulations = 5;
  hit.best_rho = -0.0396;
  hit.classification = analysis::Violation::kGuarantee;
  EXPECT_EQ(RateClaim(hit), "violation found at 100 Hz (guarantee, rho -0.0396) after 5 simulations");
  analysis::RateEvidence none;
  none.rate = 1000;
  none.simulations = 120;
  none.best_rho = 0.1555;
  EXPECT_EQ(RateClaim(none), "no violation found at 1000 Hz in 120 simulations (best rho 0.1555)");
  none.uniform_samples = 60;
  none.violation_probability_upper = 0.0487;
  EXPECT_THAT(RateClaim(none), HasSubstr("; 95 % bound on the violation probability of a uniform "
                                         "input: 0.0487 (60 uniform samples)"));
  Evidence e;
  EXPECT_EQ(RateBoundaryClaim(e), "no control-rate search was run");
  e.rate_sweep = {hit, none};
  e.fastest_falsified_rate = 100;
  e.slowest_unfalsified_rate = 1000;
  EXPECT_THAT(RateBoundaryClaim(e), HasSubstr("lies in (100, 1000] Hz"));
  EXPECT_THAT(RateBoundaryClaim(e), HasSubstr("not a proof of safety"));
  e.fastest_falsified_rate = NAN;
  EXPECT_THAT(RateBoundaryClaim(e), HasSubstr("no violation found at any rate searched (100 to "
                                              "1000 Hz)"));
  e.fastest_falsified_rate = 1000;
  e.slowest_unfalsified_rate = NAN;
  EXPECT_THAT(RateBoundaryClaim(e),
              HasSubstr("a violation was found at the fastest rate searched (1000 Hz)"));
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
  // 1 precondition + 3 runs x (1 invariant + exact) + 1 falsification run.
  EXPECT_THAT(x, HasSubstr("<testsuites name=\"apverify check cfg&lt;1&gt;\" tests=\"8\" "
                           "failures=\"1\" skipped=\"1\""));
  EXPECT_THAT(x, HasSubstr("classname=\"apverify.scenario.b\" name=\"energy_bound\""));
  EXPECT_THAT(x, HasSubstr("<skipped message=\"comparison run"));
  EXPECT_THAT(x, HasSubstr("<failure message=\"max E_A = 9000 J\">"));
}

TEST(EvidenceToHtml, SelfContainedWithVerdictAndEmbeddedFigures) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "apverify_html_test";
  std::filesystem::create_directories(dir / "figures");
  std::ofstream(dir / "figures" / "a.png", std::ios::binary) << "foobar";
  Evidence e;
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
