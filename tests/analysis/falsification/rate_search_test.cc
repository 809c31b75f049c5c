// The search at one control rate (issue 34): its runs' seeds and settings,
// the deciding run (the first whose violation replays), the same result on
// any thread count, and a violation its replay does not reproduce counted
// as a numerical disagreement, never as evidence.
#include <set>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "analysis/falsification/rate_search.h"
#include "analysis/falsification/statistics.h"
#include "analysis/simulation/scenario_yaml.h"
#include "model/file_hash.h"

namespace apverify::analysis {
namespace {

using ::testing::HasSubstr;

const std::string kControl = std::string(APVERIFY_SCENARIO_DIR) + "/mutants/ap_plus_control.yaml";

// The control scenario, 0.8 s on the fast plant: at 20 Hz a held command
// breaks the bound within a few simulations.
Scenario Control() {
  FalsifierOptions fo;
  fo.plant = PlantChoice::kFast;
  fo.duration = 0.8;
  return SearchScenario(LoadScenario(kControl), fo);
}

RateSearchOptions Options(int runs, long budget) {
  RateSearchOptions o;
  o.search.space.control_points = 4;
  o.search.space.search_start = true;
  o.runs = runs;
  o.budget = budget;
  o.master_seed = 7;
  return o;
}

// Run r: seed DeriveSeed(master, FNV-1a(label) + r); even runs the
// benchmark preset from the scenario's start (3 linear control points),
// odd runs the given space with the start searched; Nelder-Mead, the budget.
TEST(RateSearch, RunsAreSeededByLabelAndAlternateThePresetAndThePlansSpace) {
  const RateSearchOptions o = Options(4, 17);
  std::set<uint64_t> seeds;
  for (int r = 0; r < 4; ++r) {
    const FalsifierOptions fo = RateRunOptions(o, r);
    EXPECT_EQ(fo.seed, DeriveSeed(7, model::Fnv1a64("rate_search") + static_cast<uint64_t>(r)));
    seeds.insert(fo.seed);
    EXPECT_EQ(fo.optimizer, Optimizer::kNelderMead);
    EXPECT_EQ(fo.budget, 17);
    EXPECT_EQ(fo.init_samples, 1);      // the preset's Nelder-Mead settings in both
    EXPECT_EQ(fo.restart_after, 10);
    EXPECT_EQ(fo.space.search_start, r % 2 == 1) << r;
    EXPECT_EQ(fo.space.control_points, r % 2 == 0 ? 3 : 4) << r;
  }
  EXPECT_EQ(seeds.size(), 4u);
  RateSearchOptions fresh = o;
  fresh.label = "rate_search/self_check";
  EXPECT_NE(RateRunOptions(fresh, 0).seed, RateRunOptions(o, 0).seed);
  fresh.optimizers = {Optimizer::kRandom, Optimizer::kNelderMead};
  EXPECT_EQ(RateRunOptions(fresh, 0).optimizer, Optimizer::kRandom);
  EXPECT_EQ(RateRunOptions(fresh, 3).optimizer, Optimizer::kNelderMead);
}

// The first run whose violation replays decides; the runs after it are not
// counted; the result is the same on 1 and on 3 threads.
TEST(RateSearch, FirstReproducedViolationDecidesOnAnyThreadCount) {
  const Scenario s = Control();
  RateSearchOptions o = Options(6, 6);
  o.threads = 1;
  const RateSearchResult one = SearchAtRate(s, 20, o);
  ASSERT_TRUE(one.falsified()) << "20 Hz, best rho " << one.best_rho;
  EXPECT_EQ(one.runs.size(), static_cast<size_t>(one.deciding_run + 1));
  const RateRun& d = one.runs.back();
  EXPECT_TRUE(d.reproduced);
  EXPECT_TRUE(d.disagreement.empty());
  EXPECT_LE(d.result.best.robustness.rho, 0);
  for (size_t i = 0; i + 1 < one.runs.size(); ++i) EXPECT_FALSE(one.runs[i].result.falsified);
  long sims = 0;
  for (const RateRun& r : one.runs) sims += r.result.simulations;
  EXPECT_EQ(one.simulations, sims);
  EXPECT_EQ(one.Effort(), std::to_string(one.runs.size()) +
                              (one.runs.size() == 1 ? " run" : " runs") + " x 6 simulations");
  o.threads = 3;
  const RateSearchResult three = SearchAtRate(s, 20, o);
  EXPECT_EQ(three.deciding_run, one.deciding_run);
  EXPECT_EQ(three.simulations, one.simulations);
  EXPECT_EQ(three.best_rho, one.best_rho);
  ASSERT_EQ(three.runs.size(), one.runs.size());
  for (size_t i = 0; i < one.runs.size(); ++i)
    EXPECT_EQ(three.runs[i].result.best.x, one.runs[i].result.best.x) << i;
}

// A violation whose replay disagrees is not evidence: the search goes on to
// the next run, and with no run reproduced the rate is unresolved, each
// disagreement listed with its run and seed.
TEST(RateSearch, AViolationThatDoesNotReplayIsADisagreementAndTheSearchGoesOn) {
  const Scenario s = Control();
  RateSearchOptions o = Options(6, 6);
  int rejected = 0;
  o.replay_check = [&](const Counterexample& c, const Scenario&) -> std::string {
    if (rejected++ > 0) return "";
    return "searched rho " + std::to_string(c.expected_rho) + ", replayed 0.01";
  };
  const RateSearchResult r = SearchAtRate(s, 20, o);
  ASSERT_TRUE(r.falsified());
  ASSERT_EQ(r.disagreements().size(), 1u);
  EXPECT_THAT(r.disagreements()[0], HasSubstr("replayed 0.01"));
  EXPECT_THAT(r.disagreements()[0], HasSubstr("(seed "));
  EXPECT_GE(r.deciding_run, 1) << "a later run decides";
  EXPECT_TRUE(r.runs[static_cast<size_t>(r.deciding_run)].reproduced);

  o.replay_check = [](const Counterexample&, const Scenario&) { return std::string("no"); };
  const RateSearchResult none = SearchAtRate(s, 20, o);
  EXPECT_FALSE(none.falsified());
  EXPECT_EQ(none.runs.size(), 6u) << "every run spent";
  long violations = 0;
  for (const RateRun& x : none.runs) violations += x.result.falsified;
  EXPECT_GE(violations, 2);
  EXPECT_EQ(static_cast<long>(none.disagreements().size()), violations);
}

// The real replay check: a violation the search found on the fast plant
// reproduces on Simbody and finer (""); an edited record does not.
TEST(RateSearch, ReplayDisagreementNamesBothRhos) {
  const Scenario s = Control();
  const RateSearchResult r = SearchAtRate(s, 20, Options(2, 6));
  ASSERT_TRUE(r.falsified());
  const Counterexample& c = r.runs.back().counterexample;
  Scenario at = s;
  at.control_rate = 20;
  EXPECT_EQ(ReplayDisagreement(c, at, 60), "");
  Counterexample edited = c;
  edited.expected_rho = c.expected_rho - 0.05;
  const std::string why = ReplayDisagreement(edited, at, 60);
  EXPECT_THAT(why, HasSubstr("searched rho "));
  EXPECT_THAT(why, HasSubstr("replayed rho "));
  EXPECT_THAT(why, HasSubstr("(10x finer) and "));
  EXPECT_THAT(why, HasSubstr("expected.robustness"));
}

}  // namespace
}  // namespace apverify::analysis
