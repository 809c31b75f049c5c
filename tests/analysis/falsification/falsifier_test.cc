// The falsifier: the torque search space, the Clopper-Pearson bound, the
// dense-time refinement of d*, determinism over threads, and the shipped
// mutants it must falsify.
#include <cmath>
#include <cstdio>
#include <random>
#include <set>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "analysis/falsification/sampled_data_gate.h"
#include "analysis/falsification/counterexample.h"
#include "analysis/falsification/input_mapping.h"
#include "analysis/falsification/robustness.h"
#include "analysis/falsification/search.h"
#include "analysis/falsification/search_internal.h"
#include "analysis/falsification/statistics.h"
#include "analysis/simulation/scenario.h"
#include "analysis/simulation/simulator.h"
#include "model/robot_model.h"
#include "model/yaml_reader.h"
#include "tests/analysis/falsification/falsify_fixtures.h"
#include "tests/support/sanitizers.h"

namespace apverify::analysis {
namespace {

using test_fixtures::M545;
using test_fixtures::MutantPath;
using test_fixtures::ShortScenario;

// Clopper-Pearson bounds against values computed independently.
TEST(ClopperPearson, KnownValues) {
  EXPECT_NEAR(ClopperPearsonUpper(300, 0), 0.00994, 5e-5);
  EXPECT_NEAR(ClopperPearsonUpper(10, 0), 0.2589, 5e-5);
  EXPECT_NEAR(ClopperPearsonUpper(10, 0), 1 - std::pow(0.05, 0.1), 1e-9);
  // k = 1, n = 10: 0.3942 (beta quantile B^-1(0.95; 2, 9)).
  EXPECT_NEAR(ClopperPearsonUpper(10, 1), 0.3942, 5e-4);
  EXPECT_EQ(ClopperPearsonUpper(5, 5), 1.0);
  EXPECT_THROW(ClopperPearsonUpper(0, 0), std::invalid_argument);
}

// SplitMix64 is the published generator (first output for state 0), and
// neighbouring master seeds share no derived seeds.
TEST(SplitMix64, ReferenceValueAndDerivedSeeds) {
  EXPECT_EQ(SplitMix64(0), 0xE220A8397B1DCDAFull);
  std::set<uint64_t> seen;
  for (uint64_t master = 0; master < 16; ++master)
    for (uint64_t i = 0; i < 64; ++i)
      EXPECT_TRUE(seen.insert(DeriveSeed(master, i)).second) << "master " << master << " i " << i;
}

// Random search gives identical results with 1 and 2 threads for one seed.
TEST(Falsify, RandomSearchIndependentOfThreads) {
  const Scenario s = ShortScenario(0.5);
  FalsifierOptions o;
  o.optimizer = Optimizer::kRandom;
  o.budget = 4;
  o.seed = 12345;
  o.space.control_points = 3;
  o.threads = 1;
  const FalsifierResult r1 = Falsify(s, o);
  o.threads = 2;
  const FalsifierResult r2 = Falsify(s, o);
  EXPECT_EQ(r1.simulations, r2.simulations) << "seed " << o.seed;
  EXPECT_EQ(r1.best_index, r2.best_index) << "seed " << o.seed;
  EXPECT_EQ(r1.falsified, r2.falsified) << "seed " << o.seed;
  EXPECT_EQ(ToString(r1.classification), ToString(r2.classification)) << "seed " << o.seed;
  EXPECT_EQ(r1.best.robustness.rho, r2.best.robustness.rho) << "seed " << o.seed;
  EXPECT_EQ(r1.best.x, r2.best.x) << "seed " << o.seed;
  EXPECT_EQ(r1.uniform_samples, r1.simulations);
  if (!r1.falsified) {
    EXPECT_NEAR(r1.violation_probability_upper, ClopperPearsonUpper(r1.simulations, 0), 1e-12);
  }
}

// An NLopt optimizer respects the simulation budget.
TEST(Falsify, NloptRespectsBudget) {
  const Scenario s = ShortScenario(0.3);
  FalsifierOptions o;
  o.optimizer = Optimizer::kSbplx;
  o.budget = 3;
  o.seed = 9;
  o.space.control_points = 2;
  const FalsifierResult r = Falsify(s, o);
  EXPECT_LE(r.simulations, 3) << "seed " << o.seed;
  EXPECT_GE(r.simulations, 1) << "seed " << o.seed;
  o.budget = 0;  // an option Validate rejects
  EXPECT_THROW(Falsify(s, o), std::invalid_argument);
}

FalsifierOptions MutantOptions() {
  FalsifierOptions o;
  o.optimizer = Optimizer::kRandom;
  o.budget = 30;
  o.seed = 1;
  o.space.control_points = 3;
  o.space.effort_fraction = 0.5;
  return o;
}

// The benchmark's NLopt configuration (README, falsification benchmark;
// scripts/campaign_bench.sh) and campaign runs of it that falsify quickly
// (run r uses seed DeriveSeed(1, r)).
constexpr const char* kBenchOptimizer = "neldermead";
constexpr int kBenchControlPoints = 3;
constexpr int kCeilingRun = 2, kRateRun = 0, kWeakRun = 7;  // found after 2, 5 and 40
constexpr long kCeilingBudget = 20, kRateBudget = 20, kWeakBudget = 45;
FalsifierOptions BenchOptions() {
  FalsifierOptions o;
  o.space.control_points = kBenchControlPoints;
  o.space.effort_fraction = 0.5;
  o.init_samples = 1;
  o.restart_after = 10;
  o.initial_step = 1.0;
  o.box_margin = 0.5;
  o.coarse_restarts = 2;
  o.saturation_weight = 0.05;
  o.max_wall_s *= test::kWallTimeScale;  // per simulation; ASan slows it about tenfold
  return o;
}

// The easy mutants are falsified by random search within 30 simulations.
TEST(Falsify, MutantsFalsified) {
  for (const char* file : {"ap_plus_low_rate.yaml", "ap_plus_ablated.yaml"}) {
    const Scenario s = LoadScenario(MutantPath(file));
    const FalsifierOptions o = MutantOptions();
    const FalsifierResult r = Falsify(s, o);
    EXPECT_TRUE(r.falsified) << file << " seed " << o.seed << " best rho "
                             << r.best.robustness.rho;
    EXPECT_LE(r.simulations, 30) << file;
    EXPECT_LE(r.best.robustness.rho, 0) << file;
    EXPECT_NE(r.classification, Violation::kNone) << file;
    std::printf("%s: falsified after %ld simulations, rho %.4f (%s)\n", file, r.simulations,
                r.best.robustness.rho, ToString(r.classification));
  }
}

// With a violation, 1 and 3 threads stop at the same (lowest) index.
TEST(Falsify, FirstViolationIndependentOfThreads) {
  const Scenario s = LoadScenario(MutantPath("ap_plus_low_rate.yaml"));
  FalsifierOptions o = MutantOptions();
  o.budget = 6;
  o.seed = 3;
  o.threads = 1;
  const FalsifierResult r1 = Falsify(s, o);
  o.threads = 3;
  const FalsifierResult r3 = Falsify(s, o);
  EXPECT_EQ(r1.falsified, r3.falsified) << "seed " << o.seed;
  EXPECT_EQ(r1.simulations, r3.simulations) << "seed " << o.seed;
  EXPECT_EQ(r1.best_index, r3.best_index) << "seed " << o.seed;
  EXPECT_EQ(r1.best.robustness.rho, r3.best.robustness.rho) << "seed " << o.seed;
  ASSERT_TRUE(r1.falsified) << "seed " << o.seed;
  {
    EXPECT_EQ(r1.simulations, r1.best_index + 1) << "seed " << o.seed;
    EXPECT_TRUE(std::isnan(r1.violation_probability_upper));
  }
}

// Correct AP+ on the same start is not falsified within a small budget.
TEST(Falsify, ControlCaseNotFalsified) {
  const Scenario s = LoadScenario(MutantPath("ap_plus_control.yaml"));
  FalsifierOptions o = MutantOptions();
  o.budget = 10;
  const FalsifierResult r = Falsify(s, o);
  EXPECT_FALSE(r.falsified) << "seed " << o.seed << " best rho " << r.best.robustness.rho
                            << " " << ToString(r.classification);
  EXPECT_EQ(r.simulations, 10);
  EXPECT_GT(r.violation_probability_upper, 0);
  std::printf("control: best rho %.4f after %ld simulations\n", r.best.robustness.rho,
              r.simulations);
}

// A run stopped before its end (here by a wall-clock limit far below one
// tick's cost) certifies nothing: the bound counts it as a violation.
TEST(Falsify, IncompleteRunsCountAgainstTheBound) {
  const Scenario s = LoadScenario(MutantPath("ap_plus_control.yaml"));
  FalsifierOptions o = MutantOptions();
  o.optimizer = Optimizer::kRandom;
  o.budget = 3;
  o.max_wall_s = 1e-9;
  const FalsifierResult r = Falsify(s, o);
  EXPECT_EQ(r.numerical_failures, 3);
  EXPECT_EQ(r.uniform_samples, 3);
  EXPECT_EQ(r.uniform_incomplete, 3);
  EXPECT_DOUBLE_EQ(r.violation_probability_upper, 1.0);  // k = n: nothing excluded
}

// actuator_scale multiplies every joint's effort limit; a value that is not
// > 0 is an error naming file:line:column, the key, the value and the rule.
TEST(Scenario, ActuatorScale) {
  const std::string head = "name: weak\nduration: 1\n";
  const std::string rest =
      "initial:\n  q: [-0.41, 1.2172, -1.0082, -0.0067, -0.5966]\n"
      "controller:\n  type: torque_schedule\n  schedule:\n    points:\n"
      "      - {t: 0, f: [0, 0, 0, 0, 0]}\nmethod:\n  name: ap+\n";
  const Scenario plain = ParseScenario("weak.yaml", head + rest);
  EXPECT_EQ(plain.actuator_scale, 1.0);
  const Scenario weak = ParseScenario("weak.yaml", head + "actuator_scale: 0.25\n" + rest);
  EXPECT_EQ(weak.actuator_scale, 0.25);
  ASSERT_EQ(weak.robot().joints.size(), plain.robot().joints.size());
  const model::RobotModel &m_plain = *plain.model, &m_weak = *weak.model;
  // The M545's boom limit is 240 kN m (model/data/m545.yaml): 60 kN m at 0.25.
  EXPECT_NEAR(m_plain.effort_limits()[1], 240000, 1e-9);
  EXPECT_NEAR(m_weak.effort_limits()[1], 60000, 1e-9);
  EXPECT_TRUE(m_weak.effort_limits().isApprox(0.25 * m_plain.effort_limits()));
  for (const char* bad : {"0", "-0.5", ".nan", "weak"}) {
    try {
      ParseScenario("weak.yaml", head + "actuator_scale: " + bad + "\n" + rest);
      ADD_FAILURE() << "actuator_scale: " << bad << " accepted";
    } catch (const model::InputError& e) {
      EXPECT_THAT(e.what(), ::testing::HasSubstr("weak.yaml:3:17: actuator_scale")) << bad;
      EXPECT_THAT(e.what(), ::testing::HasSubstr(bad)) << bad;
    }
  }
  try {
    ParseScenario("weak.yaml", head + "actuator_scale: -2\n" + rest);
    ADD_FAILURE();
  } catch (const model::InputError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("actuator_scale = -2; must be > 0"));
  }
}

// keep_going spends the whole budget: every sample is drawn, the first
// violation is remembered, the best is the smallest rho, and the bound counts
// the violations (an unbiased sample). 1 and 2 threads agree.
TEST(Falsify, KeepGoingSearchesForTheWorst) {
  const Scenario s = LoadScenario(MutantPath("ap_plus_low_rate.yaml"));
  FalsifierOptions o = MutantOptions();
  o.budget = 4;
  o.seed = 5;
  o.keep_going = true;
  const FalsifierResult r1 = Falsify(s, o);
  EXPECT_EQ(r1.simulations, 4) << "seed " << o.seed;
  ASSERT_TRUE(r1.falsified) << "seed " << o.seed;
  EXPECT_GE(r1.first_violation_simulations, 1);
  EXPECT_LE(r1.first_violation_simulations, r1.best_index + 1);
  EXPECT_GE(r1.violations, 1);
  EXPECT_EQ(r1.uniform_violations, r1.violations);
  EXPECT_NEAR(r1.violation_probability_upper, ClopperPearsonUpper(4, r1.violations), 1e-12);
  // Stopping at the first violation finds the same first one.
  FalsifierOptions first = o;
  first.keep_going = false;
  const FalsifierResult rf = Falsify(s, first);
  EXPECT_EQ(rf.simulations, r1.first_violation_simulations) << "seed " << o.seed;
  EXPECT_LE(r1.best.robustness.rho, rf.best.robustness.rho);
  o.threads = 2;
  const FalsifierResult r2 = Falsify(s, o);
  EXPECT_EQ(r2.simulations, r1.simulations);
  EXPECT_EQ(r2.best_index, r1.best_index);
  EXPECT_EQ(r2.violations, r1.violations);
  EXPECT_EQ(r2.best.robustness.rho, r1.best.robustness.rho);
}

// Coarse to fine: a coarse NLopt run simulates constant schedules only
// (every control point equal); the box margin lets NLopt step past the
// faces, yet every simulated x is clamped into [0, 1].
TEST(Falsify, CoarseRunsSearchConstantSchedulesAndMarginsClamp) {
  const Scenario s = ShortScenario(0.3);
  FalsifierOptions o;
  o.optimizer = Optimizer::kNelderMead;
  o.space.control_points = 3;
  o.keep_going = true;
  o.seed = 5;
  o.budget = 10;
  o.restart_after = 10;
  o.coarse_restarts = 1;
  o.initial_step = 0.5;
  o.box_margin = 0.5;
  const FalsifierResult coarse = Falsify(s, o);
  ASSERT_EQ(coarse.simulations, 10);
  ASSERT_EQ(coarse.restart_seeds.size(), 1u);
  const Eigen::VectorXd& x = coarse.best.x;
  ASSERT_EQ(x.size(), 15);
  EXPECT_EQ(x.segment(0, 5), x.segment(5, 5)) << "seed " << o.seed;
  EXPECT_EQ(x.segment(0, 5), x.segment(10, 5));
  EXPECT_GE(x.minCoeff(), 0.0);
  EXPECT_LE(x.maxCoeff(), 1.0);
  // The same budget in the whole space: schedules that vary in time.
  o.coarse_restarts = 0;
  const FalsifierResult full = Falsify(s, o);
  EXPECT_NE(full.best.x.segment(0, 5), full.best.x.segment(5, 5));
  EXPECT_GE(full.best.x.minCoeff(), 0.0);
  EXPECT_LE(full.best.x.maxCoeff(), 1.0);
}

// Saturation shaping changes what NLopt minimizes, not what a violation is:
// with a huge weight on the weak-actuator mutant the shaped values go far
// below 0 at once, yet the search runs on until rho itself is <= 0 (or the
// budget is spent), and the run reported is the one of smallest rho.
TEST(Falsify, SaturationShapingKeepsTheViolationRule) {
  Scenario s = LoadScenario(MutantPath("ap_plus_weak_actuators.yaml"));
  s.duration = 1.0;
  s.integrator.type = IntegratorType::kEigenRkMerson;
  FalsifierOptions o;
  o.optimizer = Optimizer::kNelderMead;
  o.space.control_points = 2;
  o.seed = 11;
  o.budget = 12;
  o.restart_after = 12;  // one NLopt run: a stop at a shaped value <= 0 would end it early
  o.saturation_weight = 1e6;
  const FalsifierResult r = Falsify(s, o);
  EXPECT_EQ(r.restart_seeds.size(), 1u) << "seed " << o.seed;
  EXPECT_EQ(r.falsified, r.best.robustness.rho <= 0) << "seed " << o.seed;
  if (!r.falsified) EXPECT_EQ(r.simulations, o.budget);
  else EXPECT_EQ(r.first_violation_simulations, r.simulations);
  EXPECT_GT(r.best.max_saturation_ratio, 1.0);  // the box saturates these actuators
  // Unshaped, the same rule.
  o.saturation_weight = 0;
  const FalsifierResult plain = Falsify(s, o);
  EXPECT_EQ(plain.falsified, plain.best.robustness.rho <= 0);
}

// An NLopt run with init_samples first evaluates random search's own samples
// (same seed, same order), and with keep_going uses its whole budget.
TEST(Falsify, NloptInitSamplesAreRandomSearchSamples) {
  const Scenario s = ShortScenario(0.3);
  FalsifierOptions o;
  o.optimizer = Optimizer::kRandom;
  o.budget = 3;
  o.seed = 21;
  o.space.control_points = 2;
  o.keep_going = true;
  const FalsifierResult rnd = Falsify(s, o);
  o.optimizer = Optimizer::kNelderMead;
  o.init_samples = 3;
  o.budget = 5;
  const FalsifierResult nm = Falsify(s, o);
  EXPECT_EQ(nm.simulations, 5) << "seed " << o.seed;
  EXPECT_EQ(nm.uniform_samples, 3);
  EXPECT_LE(nm.best.robustness.rho, rnd.best.robustness.rho) << "seed " << o.seed;
  if (nm.best_index < 3) {
    EXPECT_EQ(nm.best_index, rnd.best_index);
    EXPECT_EQ(nm.best.x, rnd.best.x);
  }
  EXPECT_FALSE(std::isnan(nm.violation_probability_upper));
}

// The guarantee from any safe start: correct AP+ (the control mutant, at 1
// kHz) is not violated by seeded random torques from seeded random starts
// of the safe start set, and the search gives the same result with 1 and 2
// threads. Every simulated start is inside the set.
TEST(Falsify, SearchedStartsKeepTheGuaranteeOnCorrectApPlus) {
  Scenario s = LoadScenario(MutantPath("ap_plus_control.yaml"));
  s.duration = 1.0;
  s.integrator.type = IntegratorType::kEigenRkMerson;
  FalsifierOptions o;
  o.optimizer = Optimizer::kRandom;
  o.budget = 40;
  o.seed = 3;
  o.keep_going = true;
  o.space.control_points = 2;
  o.space.search_start = true;
  o.threads = 1;
  const FalsifierResult one = Falsify(s, o);
  o.threads = 2;
  const FalsifierResult two = Falsify(s, o);
  EXPECT_FALSE(one.falsified) << "seed " << o.seed << " rho " << one.best.robustness.rho;
  EXPECT_EQ(one.simulations, 40);
  EXPECT_EQ(one.numerical_failures, 0);
  EXPECT_EQ(one.best.x, two.best.x);
  EXPECT_EQ(one.best.robustness.rho, two.best.robustness.rho);
  EXPECT_EQ(one.rejected_starts, two.rejected_starts);
  EXPECT_FALSE(std::isnan(one.violation_probability_upper));
  // The best run started where its x says, inside the set, and not at the
  // scenario's own start.
  const model::RobotModel& model = *s.model;
  const InputMapping m(s, model, o.space);
  auto data = model.MakeData();
  Eigen::VectorXd q0, qdot0;
  EXPECT_EQ(m.StartState(one.best.x, model, data.get(), &q0, &qdot0), 0.0);
  EXPECT_EQ(q0, one.best.q0);
  EXPECT_EQ(qdot0, one.best.qdot0);
  EXPECT_GT((q0 - s.q0).norm(), 1e-6);
  // NLopt with searched starts: rejected proposals are not simulations.
  o.optimizer = Optimizer::kNelderMead;
  o.init_samples = 3;
  o.budget = 12;
  long simulated = 0;
  o.on_progress = [&](long, double) { ++simulated; };
  const FalsifierResult nm = Falsify(s, o);
  EXPECT_EQ(nm.simulations, 12);
  EXPECT_EQ(simulated, 12);  // rejected proposals are not simulated
  EXPECT_FALSE(nm.falsified);
}

// The graded mutants are each falsified within a small budget by the
// benchmark's NLopt configuration (seeds of campaign runs that are quick);
// the replay at 10x tighter integrator accuracy reproduces rho within 0.01
// and its sign, and the exact tier confirms the distance at the critical
// configuration. The classes name the cause: AP's violations are "baseline"
// (the classic method has no guarantee), those of a law with parts switched
// off or with E_A,max >= V_c_hat are "precondition" (the method's premises
// are not met), the weak-actuator mutant's are "assumption" (saturated
// forces), and the rate mutants' (the law as specified, sampled at 10 and
// 120 Hz) "precondition": at those rates the sampled-data bound fails (it
// holds from 960 Hz), so they are outside the guarantee's premises.
struct MutantCase {
  const char* file;
  const char* optimizer;
  int run;       // campaign run: seed DeriveSeed(1, run)
  long budget;
  const char* classification;
};

void FalsifyAndReplay(const std::vector<MutantCase>& cases) {
  for (const MutantCase& c : cases) {
    Scenario s = LoadScenario(MutantPath(c.file));
    AttachSampledData(&s);  // as falsify and campaign classify
    FalsifierOptions o = BenchOptions();
    ASSERT_TRUE(ParseOptimizer(c.optimizer, &o.optimizer)) << c.optimizer;
    o.seed = DeriveSeed(1, static_cast<uint64_t>(c.run));
    o.budget = c.budget;
    const FalsifierResult r = Falsify(s, o);
    ASSERT_TRUE(r.falsified) << c.file << " seed " << o.seed << " best rho "
                             << r.best.robustness.rho;
    EXPECT_STREQ(ToString(r.classification), c.classification) << c.file;
    EXPECT_EQ(r.first_violation_simulations, r.simulations) << c.file;
    std::printf("%s: falsified after %ld simulations (%s), rho %.4f (%s)\n", c.file,
                r.simulations, c.optimizer, r.best.robustness.rho, ToString(r.classification));

    // Replay.
    Scenario tight = s;
    tight.integrator.accuracy = s.integrator.accuracy / 10;
    const model::RobotModel& model = *s.model;
    const InputMapping mapping(s, model, o.space);
    const Counterexample cex = MakeCounterexample(s, o, r);
    EXPECT_TRUE(mapping.WithinBounds(cex.torques)) << c.file;
    const Evaluation replay = EvaluateInput(tight, mapping, cex.x, 60 * test::kWallTimeScale);
    EXPECT_LE(replay.robustness.rho, 0) << c.file;
    EXPECT_NEAR(replay.robustness.rho, cex.expected_rho, 0.01) << c.file;
    EXPECT_STREQ(ToString(replay.classification), c.classification) << c.file;
    EXPECT_FALSE(replay.left_joint_range) << c.file << ": a run the machine could not make";
    EXPECT_LE(replay.max_range_excursion, model::kJointRangeTolerance) << c.file;
    ASSERT_EQ(replay.robustness.q_at_min_distance.size(), 5) << c.file;
    auto data = model.MakeData();
    model::Proximity prox = model.MakeProximity();
    model.SetState(replay.robustness.q_at_min_distance, Eigen::VectorXd::Zero(5), data.get());
    model.CalcProximity(data.get(), s.params.ap_plus.d0, geometry::Backend::kExact, &prox);
    EXPECT_NEAR(prox.closest.distance, replay.robustness.min_distance, 1e-6) << c.file;
  }
}

TEST(Falsify, EasyMutantsFalsifiedAndReplayed) {
  FalsifyAndReplay({
      {"ap_baseline.yaml", "random", 0, 5, "baseline"},
      {"ap_plus_ablated.yaml", "random", 0, 5, "precondition"},
      {"ap_plus_no_limiting.yaml", "random", 0, 5, "precondition"},
      {"ap_plus_low_rate.yaml", "random", 0, 5, "precondition"},
  });
}

TEST(Falsify, GradedMutantsFalsifiedAndReplayed) {
  FalsifyAndReplay({
      {"ap_plus_energy_ceiling_above_bound.yaml", kBenchOptimizer, kCeilingRun, kCeilingBudget,
       "precondition"},
      {"ap_plus_moderate_rate.yaml", kBenchOptimizer, kRateRun, kRateBudget, "precondition"},
      {"ap_plus_weak_actuators.yaml", kBenchOptimizer, kWeakRun, kWeakBudget, "assumption"},
  });
}

}  // namespace
}  // namespace apverify::analysis
