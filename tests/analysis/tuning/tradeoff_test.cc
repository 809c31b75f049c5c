// The trade-off between reach and energy margin: the config's tradeoff block
// and its errors, the margins (the chosen one among them), and a small M545
// trade-off: at least five points each with its fit, metrics and
// falsifications, the fit on the margin's precondition, reach that does not
// fall as the margin shrinks, the violations marked, and the same result
// with one and two threads.
#include <cmath>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "analysis/tuning/tradeoff.h"
#include "analysis/tuning/tune_config.h"
#include "model/yaml_reader.h"

namespace apverify::analysis {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

const std::string kScenarioDir = APVERIFY_SCENARIO_DIR;

std::string AllMessages(const model::InputError& e) {
  std::string all;
  for (const auto& m : e.messages()) all += m + "\n";
  return all;
}

// A static problem on the M545 whose fit ends on E_A_max <= V_c_hat - margin
// (V_c_hat = alpha d0 = 8000 J with Table 1's alpha and d0).
std::string Config(const std::string& falsify, const std::string& tradeoff) {
  return "name: tradeoff_test\nseed: 5\nbase: " + kScenarioDir + "/exp2_narrow_passage.yaml\n" +
         "parameters:\n"
         "  E_A_trans: {lower: 3000, upper: 7800}\n"
         "  E_A_max: {lower: 5000, upper: 8000}\n"
         "  d_end: {lower: 0.05, upper: 0.18}\n"
         "constraints: {energy_margin: 500, energy_gap: 200, distance_gap: 0.02}\n"
         "objectives: [{metric: position_access, target: 1.0}]\n"
         "prior_weight: 0.01\n"
         "static: {samples: 300, voxel: 0.5}\n"
         "solver: {max_iterations: 15, threads: 2}\n"
         "falsify: " + falsify + "\n" + tradeoff;
}

const std::string kControl = "{scenario: " + kScenarioDir +
                             "/mutants/ap_plus_control.yaml, budget: 2, duration: 0.5}";

// New keys' errors: file:line:col, the key, the value and the rule.
TEST(TradeoffConfigTest, ErrorsNameFileLineKeyValueAndRule) {
  try {
    ParseTuneConfig("bad.yaml",
                    Config(kControl, "tradeoff:\n"
                                     "  margins: [2000, 2000, -5, 4000]\n"
                                     "  falsify_budget: 0\n"
                                     "  rates: [100, 50]\n"
                                     "  rate_runs: 0\n"
                                     "  colour: red\n"));
    FAIL() << "no error";
  } catch (const model::InputError& e) {
    const std::string all = AllMessages(e);
    EXPECT_THAT(all, HasSubstr("bad.yaml:15:"));
    EXPECT_THAT(all, HasSubstr("tradeoff.margins[1] = 2000; margins must be strictly descending"));
    EXPECT_THAT(all, HasSubstr("tradeoff.margins[2] = -5; must be > 0"));
    EXPECT_THAT(all, HasSubstr("tradeoff.margins[3] = 4000; margins must be strictly descending"));
    EXPECT_THAT(all, HasSubstr("bad.yaml:16:"));
    EXPECT_THAT(all, HasSubstr("tradeoff.falsify_budget = 0; must be >= 1"));
    EXPECT_THAT(all, HasSubstr("bad.yaml:17:"));
    EXPECT_THAT(all, HasSubstr("tradeoff.rates[1] = 50; rates must be strictly ascending"));
    EXPECT_THAT(all, HasSubstr("bad.yaml:18:"));
    EXPECT_THAT(all, HasSubstr("tradeoff.rate_runs = 0; must be an integer >= 1 and <= 64"));
    EXPECT_THAT(all, HasSubstr("colour"));
  }
  try {
    ParseTuneConfig("bad.yaml", Config(kControl, "tradeoff: {margins: 500}\n"));
    FAIL() << "no error";
  } catch (const model::InputError& e) {
    EXPECT_THAT(AllMessages(e),
                HasSubstr("bad.yaml:14:21: tradeoff.margins = 500; must be a list of numbers"));
  }
  try {
    ParseTuneConfig("bad.yaml", Config(kControl, "tradeoff: {margins: []}\n"));
    FAIL() << "no error";
  } catch (const model::InputError& e) {
    EXPECT_THAT(AllMessages(e), HasSubstr("tradeoff.margins = []; must list at least one margin"));
  }
  // No margins at all: named, not a crash (a fuzz finding: the parser asked
  // a missing key whether it was a list, and yaml-cpp threw).
  try {
    ParseTuneConfig("bad.yaml", Config(kControl, "tradeoff: {falsify_budget: 2}\n"));
    FAIL() << "no error";
  } catch (const model::InputError& e) {
    EXPECT_THAT(AllMessages(e), HasSubstr("tradeoff.margins"));
    EXPECT_THAT(AllMessages(e), HasSubstr("missing"));
  }
  // A margin no parameters within the boxes meet: E_A_max <= 8000 - 3500 <
  // its lower bound 5000.
  try {
    ParseTuneConfig("bad.yaml", Config(kControl, "tradeoff: {margins: [3500, 500]}\n"));
    FAIL() << "no error";
  } catch (const model::InputError& e) {
    const std::string all = AllMessages(e);
    EXPECT_THAT(all, HasSubstr("bad.yaml:14:22: tradeoff.margins[0] = 3500; no parameters within "
                               "the bounds meet the preconditions with this margin"));
    EXPECT_THAT(all, Not(HasSubstr("margins[1]")));
  }
}

// The margins: the listed ones, largest first, with the config's
// energy_margin (the chosen point) among them once.
TEST(TradeoffConfigTest, MarginsIncludeTheChosenOne) {
  TuneConfig c = ParseTuneConfig(
      "t.yaml", Config(kControl, "tradeoff: {margins: [3000, 1000, 100], rates: [50]}\n"));
  EXPECT_EQ(c.tradeoff.falsify_budget, 20);
  EXPECT_EQ(c.tradeoff.rates, std::vector<double>{50});
  std::vector<TradeoffMargin> m = TradeoffMargins(c);
  ASSERT_EQ(m.size(), 4u);
  EXPECT_EQ(m[1].margin, 1000);
  EXPECT_EQ(m[2].margin, 500);
  EXPECT_EQ(m[2].source, MarginSource::kChosen);
  EXPECT_EQ(m[0].source, MarginSource::kConfig);
  c = ParseTuneConfig("t.yaml", Config(kControl, "tradeoff: {margins: [3000, 500, 100]}\n"));
  m = TradeoffMargins(c);
  ASSERT_EQ(m.size(), 3u);
  EXPECT_EQ(m[1].source, MarginSource::kChosen);
  c = ParseTuneConfig("t.yaml", Config(kControl, ""));
  EXPECT_TRUE(TradeoffMargins(c).empty());
  // The shipped config has at least five margins.
  EXPECT_GE(TradeoffMargins(LoadTuneConfig(kScenarioDir + "/tune/m545_tune.yaml")).size(), 5u);
}

// Six margins on the M545: every point has its fit, metrics and
// falsifications; the fit sits on the margin's precondition (E_A_max =
// min(8000, max(5000, 8000 - margin)) J, E_A_trans 200 J below, d_end no
// higher than d0 - E_A_trans / alpha or at its lower bound); reach does not fall as the margin shrinks; the 10 Hz
// rate (far too slow, as the low-rate mutant shows) is violated at every
// point; 1 and 2 threads give the same figures bit for bit.
TEST(TradeoffM545Test, SmallTradeoffIsMonotoneMarkedAndThreadIndependent) {
  TuneConfig c = ParseTuneConfig(
      "t.yaml", Config(kControl, "tradeoff: {margins: [3000, 2000, 1500, 1000, 250, 100], "
                                 "falsify_budget: 2, rates: [10]}\n"));
  const ReachabilitySetup setup = BuildReachabilitySetup(c);
  c.threads = 2;
  const TradeoffResult two = RunTradeoff(c, setup);
  c.threads = 1;
  const TradeoffResult one = RunTradeoff(c, setup);
  ASSERT_EQ(two.points.size(), 7u);
  EXPECT_EQ(two.threads, 2);
  EXPECT_EQ(one.threads, 1);
  double reach_before = -1;
  for (size_t i = 0; i < two.points.size(); ++i) {
    const TradeoffPoint& p = two.points[i];
    const double margin = p.margin.margin;
    SCOPED_TRACE("margin " + std::to_string(margin));
    EXPECT_TRUE(p.fit.usable) << p.fit.termination;
    EXPECT_EQ(p.chosen(), margin == 500);
    EXPECT_NEAR(p.fit.fitted.E_A_max, std::min(8000.0, std::max(5000.0, 8000 - margin)), 1e-6);
    EXPECT_NEAR(p.fit.fitted.E_A_trans, p.fit.fitted.E_A_max - 200, 1e-6);
    // d* > max(d_end, d0 - E_A,trans / alpha) as small as E_A,trans allows.
    EXPECT_NEAR(RequiredDistance(p.fit.fitted),
                std::max(0.05, 0.8 - p.fit.fitted.E_A_trans / 10000), 1e-9);
    const double reach = p.metrics.Hard(Metric::kPositionAccess);
    EXPECT_FALSE(std::isnan(reach));
    EXPECT_GE(reach, reach_before) << "reach fell as the margin shrank";
    reach_before = reach;
    EXPECT_GE(p.falsification.simulations, 1);
    EXPECT_FALSE(std::isnan(p.falsification.best.robustness.rho));
    ASSERT_EQ(p.rates.size(), 2u);  // 10 Hz and the scenario's 1000 Hz
    EXPECT_EQ(p.rates[0].rate, 10);
    EXPECT_TRUE(p.rates[0].falsified);
    EXPECT_EQ(p.fastest_violated_rate, p.rates[1].falsified ? 1000 : 10);
    EXPECT_EQ(p.rates[1].rate, 1000);
    // Each rate searched as certify searches one: rate_runs (2) runs of
    // falsify_budget simulations, up to the first violation that replays.
    for (const TradeoffRate& x : p.rates) {
      EXPECT_EQ(x.runs_planned, 2);
      EXPECT_EQ(x.budget, 2);
      EXPECT_GE(x.runs, 1);
      EXPECT_LE(x.simulations, 2L * x.runs);
      EXPECT_FALSE(x.unresolved);
    }
    EXPECT_EQ(p.rates[0].runs, 1) << "10 Hz: the first run's violation decides";
    EXPECT_THAT(SearchBoundary(p), HasSubstr("(2 runs x 2 simulations)"));
    if (!p.rates[1].falsified) {
      EXPECT_EQ(p.slowest_unfalsified_rate, 1000);
    } else {
      EXPECT_TRUE(std::isnan(p.slowest_unfalsified_rate));
    }
    // Independent of the thread count.
    const TradeoffPoint& q = one.points[i];
    EXPECT_EQ(q.fit.fitted.E_A_trans, p.fit.fitted.E_A_trans);
    EXPECT_EQ(q.fit.final_cost, p.fit.final_cost);
    for (int m = 0; m < kNumMetrics; ++m)
      if (!std::isnan(p.metrics.hard[m])) {
        EXPECT_EQ(q.metrics.hard[m], p.metrics.hard[m]);
      }
    EXPECT_EQ(q.falsification.best.robustness.rho, p.falsification.best.robustness.rho);
    EXPECT_EQ(q.rates[0].best_rho, p.rates[0].best_rho);
  }
  // The extremes differ: the margin buys reach.
  EXPECT_GT(two.points.back().metrics.Hard(Metric::kPositionAccess),
            two.points.front().metrics.Hard(Metric::kPositionAccess));
}

// At 10 Hz the falsifier finds a violation at once (the low-rate mutant):
// each point's falsification is marked, with its classification.
TEST(TradeoffM545Test, ViolationsAreMarked) {
  const TuneConfig c = ParseTuneConfig(
      "t.yaml", Config("{scenario: " + kScenarioDir +
                           "/mutants/ap_plus_low_rate.yaml, budget: 2, duration: 1.0}",
                       "tradeoff: {margins: [2000, 500], falsify_budget: 2}\n"));
  const TradeoffResult r = RunTradeoff(c, BuildReachabilitySetup(c));
  ASSERT_EQ(r.points.size(), 2u);
  for (const TradeoffPoint& p : r.points) {
    EXPECT_TRUE(p.falsification.falsified) << p.margin.margin;
    EXPECT_LE(p.falsification.best.robustness.rho, 0.0);
    EXPECT_NE(p.falsification.classification, Violation::kNone);
    ASSERT_EQ(p.rates.size(), 1u);
    EXPECT_EQ(p.fastest_violated_rate, 10);
    EXPECT_TRUE(std::isnan(p.slowest_unfalsified_rate));
  }
}

}  // namespace
}  // namespace apverify::analysis
