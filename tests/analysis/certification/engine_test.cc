// The certification engine stage by stage, through the library (no binary,
// no files): what each stage adds to the evidence, what it hands its hooks,
// and the verdict it leads to.
#include <map>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "analysis/certification/certify_config.h"
#include "analysis/certification/engine.h"
#include "analysis/safety/safety_laws.h"

namespace apverify::analysis {
namespace {

using ::testing::HasSubstr;

const std::string kQuick = std::string(APVERIFY_TEST_DATA_DIR) + "/certify/quick.yaml";

// Records what the engine hands its hooks.
struct Recorder {
  std::vector<std::string> stages;
  std::map<std::string, Counterexample> counterexamples;
  std::vector<std::string> experiments;
  long progress_calls{0};
  CertificationHooks Hooks() {
    CertificationHooks h;
    h.on_stage = [this](const std::string& line) { stages.push_back(line); };
    h.on_search_progress = [this](const std::string&, long, long, double) { ++progress_calls; };
    h.on_counterexample = [this](const Counterexample& c, const std::string& file) {
      counterexamples[file] = c;
      return true;
    };
    h.on_experiment = [this](const ExperimentResult& x) {
      experiments.push_back(x.spec.key);
      return std::vector<std::pair<std::string, std::string>>{{"figures/" + x.spec.key + ".png",
                                                               x.spec.title}};
    };
    return h;
  }
};

// Stage 1 (the constructor) summarises the robot; stage 2 adds one run per
// scenario with every invariant judged and its closest approach checked by
// the exact tier (which agrees with the fast tier to 1e-9 m).
TEST(Certification, SuiteStageMonitorsEveryScenario) {
  const CertifyConfig config = LoadCertifyConfig(kQuick);
  Recorder rec;
  Certification c(config, {}, rec.Hooks());
  EXPECT_EQ(c.evidence().robot.dofs.size(), 5u);
  EXPECT_EQ(c.evidence().robot.collision_pairs, 31);
  c.RunSuite();
  const Evidence& e = c.evidence();
  ASSERT_EQ(e.runs.size(), config.scenarios.size());
  const RunEvidence& r = e.runs.front();
  EXPECT_EQ(r.group, "scenario");
  EXPECT_TRUE(r.completed);
  EXPECT_EQ(r.invariants.size(), InvariantIds().size());
  EXPECT_TRUE(r.exact.evaluated);
  EXPECT_NEAR(r.exact.exact, r.exact.fast, 1e-9);
  EXPECT_GT(r.min_distance, 0);
  EXPECT_THAT(rec.stages.front(), HasSubstr("validating the robot"));
}

// Stage 4 records one falsification run per scenario x optimizer x run,
// re-simulates its worst input under the monitor, and hands a violation's
// counterexample to the hook under a stable name with its replay command.
TEST(Certification, FalsificationStageOnAMutantHandsOverTheCounterexample) {
  CertifyConfig config = LoadCertifyConfig(kQuick);
  // The 10 Hz mutant: a sampled-data violation a few random inputs find.
  Scenario mutant = LoadScenario(std::string(APVERIFY_SCENARIO_DIR) + "/mutants/ap_plus_low_rate.yaml");
  config.falsification.scenarios = {mutant};
  config.falsification.search.budget = 6;
  CertificationOptions o;
  o.out = "OUT";
  Recorder rec;
  Certification c(config, o, rec.Hooks());
  c.RunFalsification();
  const Evidence& e = c.evidence();
  ASSERT_EQ(e.falsification.size(), 1u);
  const FalsificationEvidence& f = e.falsification.front();
  ASSERT_TRUE(f.falsified) << "best rho " << f.best_rho;
  EXPECT_LE(f.best_rho, 0);
  EXPECT_EQ(f.counterexample_file, "counterexamples/1_ap_plus_low_rate_random_run0.json");
  EXPECT_EQ(f.replay_command,
            "apverify replay 'OUT/counterexamples/1_ap_plus_low_rate_random_run0.json'");
  ASSERT_EQ(rec.counterexamples.count(f.counterexample_file), 1u);
  const Counterexample& cx = rec.counterexamples[f.counterexample_file];
  EXPECT_DOUBLE_EQ(cx.expected_rho, f.best_rho);
  EXPECT_EQ(cx.control_rate, 10);
  // The worst input re-simulated under the monitor is a run of its own.
  ASSERT_EQ(e.runs.size(), 1u);
  EXPECT_EQ(e.runs.front().group, "falsification");
  EXPECT_GT(rec.progress_calls, 0);
  const Evidence done = c.Finish();
  EXPECT_FALSE(done.pass);
  EXPECT_THAT(done.reasons.back(), HasSubstr("replay: apverify replay"));
}

// Stage 5 searches every rate of the sweep, then bisects between the fastest
// falsified rate and the next unfalsified one; the boundary is the interval
// between them; a violation at or above the required rate fails the verdict,
// one below it does not.
TEST(Certification, RateSearchBisectsTheBoundaryAndGatesTheRequiredRate) {
  CertifyConfig config = LoadCertifyConfig(kQuick);
  config.rate_sweep.rates = {10, 1000};
  config.rate_sweep.budget = 3;
  config.rate_sweep.max_probes = 2;
  config.rate_sweep.runs = 1;
  config.rate_sweep.probe_runs = 1;
  config.rate_sweep.required_rate = 1000;
  config.falsification.search.duration = 2.5;
  config.floor = EvidenceFloor{0, 0, 0, 0};  // the rate stage alone decides here
  Certification c(config, {}, {});
  c.RunRateSweep();
  Evidence e = c.evidence();
  long probes = 0, checks = 0;
  for (size_t i = 0; i < e.rate_sweep.size(); ++i) {
    if (i > 0) {
      EXPECT_LE(e.rate_sweep[i - 1].rate, e.rate_sweep[i].rate) << "ascending";
    }
    probes += e.rate_sweep[i].probe;
    checks += e.rate_sweep[i].self_check;
    EXPECT_GT(e.rate_sweep[i].simulations, 0);
    EXPECT_EQ(e.rate_sweep[i].budget, 3);
    // Sweep rates 1 run, probes 1, the self-check twice the probes' runs.
    EXPECT_EQ(e.rate_sweep[i].runs_planned, e.rate_sweep[i].self_check ? 2 : 1);
  }
  EXPECT_GE(probes, 1) << "a bisection probe between 10 and 1000 Hz";
  EXPECT_LE(probes, 2);
  EXPECT_GE(checks, 1) << "the slowest clean rate self-checked";
  EXPECT_LE(checks, 3);
  EXPECT_EQ(static_cast<long>(e.rate_sweep.size()), 2 + probes + checks);
  EXPECT_EQ(e.rate_sweep.front().rate, 10);
  EXPECT_TRUE(e.rate_sweep.front().falsified) << "10 Hz, best rho " << e.rate_sweep[0].best_rho;
  EXPECT_FALSE(e.rate_sweep.back().falsified);
  // The first probe is the geometric mean, sqrt(10 * 1000) = 100; the next
  // halves whichever side of it the boundary lies (sqrt(10 * 100) = 32 or
  // sqrt(100 * 1000) = 316).
  bool has_100 = false;
  for (const RateEvidence& r : e.rate_sweep) {
    has_100 = has_100 || r.rate == 100;
    if (r.probe) {
      EXPECT_TRUE(r.rate == 100 || r.rate == 32 || r.rate == 316) << r.rate;
    }
  }
  EXPECT_TRUE(has_100);
  ASSERT_TRUE(std::isfinite(e.fastest_falsified_rate));
  EXPECT_LT(e.fastest_falsified_rate, e.slowest_unfalsified_rate);
  for (const RateEvidence& r : e.rate_sweep)
    if (r.rate > e.fastest_falsified_rate) {
      EXPECT_FALSE(r.falsified) << r.rate;
    }
  DecideVerdict(&e);
  EXPECT_TRUE(e.pass) << "no violation at 1000 Hz: " << (e.reasons.empty() ? "" : e.reasons[0]);
  e.required_rate = 10;
  DecideVerdict(&e);
  EXPECT_FALSE(e.pass);
  ASSERT_FALSE(e.reasons.empty());
  EXPECT_THAT(e.reasons.front(), HasSubstr("control rate 10 Hz (required: 10 Hz or faster)"));
}

// The whole control-rate search (sweep, bisection, self-checks) gives the
// same evidence on 1 and on 2 threads; its self-check finds what the weak
// first search (1 run of 3 simulations per rate) missed at 50 Hz.
TEST(Certification, RateSearchIsTheSameOnAnyThreadCountAndSelfChecks) {
  const CertifyConfig config =
      LoadCertifyConfig(std::string(APVERIFY_TEST_DATA_DIR) + "/certify/self_check.yaml");
  std::vector<std::vector<RateEvidence>> got;
  for (int threads : {1, 2}) {
    CertificationOptions o;
    o.threads = threads;
    Certification c(config, o, {});
    c.RunRateSweep();
    got.push_back(c.evidence().rate_sweep);
  }
  ASSERT_EQ(got[0].size(), got[1].size());
  bool missed = false;
  for (size_t i = 0; i < got[0].size(); ++i) {
    const RateEvidence &a = got[0][i], &b = got[1][i];
    EXPECT_EQ(a.rate, b.rate) << i;
    EXPECT_EQ(a.self_check, b.self_check) << i;
    EXPECT_EQ(a.probe, b.probe) << i;
    EXPECT_EQ(a.runs, b.runs) << i;
    EXPECT_EQ(a.simulations, b.simulations) << i;
    EXPECT_EQ(a.best_rho, b.best_rho) << i;
    EXPECT_EQ(a.falsified, b.falsified) << i;
    EXPECT_EQ(a.counterexample_file, b.counterexample_file) << i;
    missed = missed || (a.self_check && a.falsified && a.rate == 50);
  }
  EXPECT_TRUE(missed) << "the self-check at 50 Hz finds a violation";
}

// The small planar arm's config (tests/data/arm3, the rate boundary bench's
// third robot) stays loadable: three revolute dofs, the default rate search.
TEST(Certification, SmallArmConfigLoads) {
  const CertifyConfig c =
      LoadCertifyConfig(std::string(APVERIFY_TEST_DATA_DIR) + "/certify/arm3_ap_plus.yaml");
  EXPECT_EQ(c.robot.name, "arm3");
  EXPECT_EQ(c.scenarios.size(), 1u);
  EXPECT_EQ(c.rate_sweep.runs, 4);
  EXPECT_EQ(c.rate_sweep.probe_runs, 8);
  EXPECT_DOUBLE_EQ(c.params.ap_plus.alpha * c.params.ap_plus.d0, 5.0);  // V_c_hat [J]
}

// Stage 3 runs the three experiments, each AP run a comparison only, and
// lists the figures the hook returns.
TEST(Certification, ExperimentStageRunsBothMethodsAndListsTheFigures) {
  CertifyConfig config = LoadCertifyConfig(kQuick);
  config.experiment_duration = 0.3;
  Recorder rec;
  Certification c(config, {}, rec.Hooks());
  c.RunExperiments();
  const Evidence& e = c.evidence();
  EXPECT_EQ(rec.experiments, (std::vector<std::string>{"exp1", "exp2", "exp3"}));
  ASSERT_EQ(e.runs.size(), 6u);
  for (size_t i = 0; i < e.runs.size(); ++i) {
    EXPECT_EQ(e.runs[i].counts, i % 2 == 1) << e.runs[i].name;  // AP+ decides
    EXPECT_EQ(e.runs[i].method, i % 2 == 1 ? Method::kApPlus : Method::kAp);
  }
  EXPECT_EQ(e.figures.size(), 3u);
  EXPECT_THAT(e.experiments_table, HasSubstr("ap+"));
}

}  // namespace
}  // namespace apverify::analysis
