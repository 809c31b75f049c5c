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
#include "tests/support/sanitizers.h"

namespace apverify::analysis {
namespace {

const model::RobotDescription& M545() {
  static const model::RobotDescription d = model::LoadRobotDescription(model::BuiltinRobotPath());
  return d;
}

// AP+ on the M545, a short horizon at 1 kHz sampled control.
Scenario ShortScenario(double duration) {
  Scenario s;
  s.name = "falsifier_test";
  s.model = std::make_shared<const model::RobotModel>(M545());
  s.q0 = (Eigen::VectorXd(5) << 0.0, 0.5, -0.2, 0.3, -0.6).finished();
  s.qdot0 = Eigen::VectorXd::Zero(5);
  s.controller.type = ControllerSpec::Type::kTorqueSchedule;
  s.controller.torque_schedule =
      Trajectory({0.0}, {Eigen::VectorXd::Zero(5)}, Interpolation::kConstant);
  s.method = Method::kApPlus;
  s.duration = duration;
  s.control_rate = 1000;
  s.trace_rate = 100;
  return s;
}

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

// Any decision vector in [0,1]^(K*N) maps to control points inside the bounds,
// the corners to the bounds, and the bounds inside the actuator limits.
TEST(InputMapping, WithinBounds) {
  const Scenario s = ShortScenario(2.0);
  const model::RobotModel& model = *s.model;
  for (Interpolation interp :
       {Interpolation::kConstant, Interpolation::kLinear, Interpolation::kPchip}) {
    SearchSpace space;
    space.control_points = 5;
    space.interpolation = interp;
    space.effort_fraction = 0.3;
    const InputMapping m(s, model, space);
    ASSERT_EQ(m.dim(), 25);
    const Eigen::VectorXd effort = model.effort_limits();
    for (int i = 0; i < 5; ++i) {
      EXPECT_GE(m.lower()[i], -effort[i]);
      EXPECT_LE(m.upper()[i], effort[i]);
      EXPECT_LE(m.upper()[i] - m.lower()[i], 2 * 0.3 * effort[i] + 1e-9);
    }
    const uint64_t seed = 42;
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0, 1);
    for (int trial = 0; trial < 50; ++trial) {
      Eigen::VectorXd x(25);
      for (int j = 0; j < 25; ++j) x[j] = u(rng);
      EXPECT_TRUE(m.WithinBounds(m.ControlPoints(x))) << "seed " << seed << " trial " << trial;
      const Trajectory traj = m.Schedule(x);
      Eigen::VectorXd f(5);
      for (double t = 0; t <= 2.0; t += 0.05) {
        traj.Evaluate(t, &f);
        for (int i = 0; i < 5; ++i) {
          EXPECT_GE(f[i], m.lower()[i] - 1e-6) << "seed " << seed << " t " << t;
          EXPECT_LE(f[i], m.upper()[i] + 1e-6) << "seed " << seed << " t " << t;
        }
      }
    }
    const auto lo = m.ControlPoints(Eigen::VectorXd::Zero(25));
    const auto hi = m.ControlPoints(Eigen::VectorXd::Ones(25));
    EXPECT_TRUE(lo[2].isApprox(m.lower()));
    EXPECT_TRUE(hi[4].isApprox(m.upper()));
    EXPECT_EQ(m.times().front(), 0.0);
    EXPECT_EQ(m.times().back(), 2.0);
  }
  SearchSpace bad;
  bad.control_points = 0;
  EXPECT_THROW(InputMapping(s, model, bad), std::invalid_argument);
}

// Two tick states on either side of a configuration with a smaller distance:
// the refinement finds the dip that the ticks' own values miss.
TEST(Refinement, CatchesDipBetweenTicks) {
  const model::RobotModel model(M545());
  auto data = model.MakeData();
  model::Proximity prox = model.MakeProximity();
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(5);
  auto d_at = [&](const Eigen::VectorXd& q) {
    model.SetState(q, zero, data.get());
    model.CalcProximity(data.get(), INFINITY, geometry::Backend::kFast, &prox);
    return prox.closest.distance;
  };
  const uint64_t seed = 7;
  std::mt19937_64 rng(seed);
  const Eigen::VectorXd lo = model.lower_limits(), hi = model.upper_limits();
  bool found = false;
  for (int attempt = 0; attempt < 400 && !found; ++attempt) {
    // A sweep of one joint over its range, the others at random.
    Eigen::VectorXd q(5);
    for (int i = 0; i < 5; ++i)
      q[i] = std::uniform_real_distribution<double>(lo[i], hi[i])(rng);
    const int joint = 1 + static_cast<int>(rng() % 4);
    Eigen::VectorXd a = q, b = q;
    a[joint] = lo[joint];
    b[joint] = hi[joint];
    const int n = 60;
    std::vector<double> d(n + 1);
    for (int k = 0; k <= n; ++k) d[k] = d_at(a + (b - a) * k / double(n));
    for (int m = 2; m < n - 1 && !found; ++m) {
      if (!(d[m] > 0.02 && d[m] < 0.8 && d[m] < d[m - 1] && d[m] < d[m + 1])) continue;
      // Ticks one grid step before and after the dip, well above it.
      const Eigen::VectorXd qa = a + (b - a) * (m - 1) / double(n);
      const Eigen::VectorXd qb = a + (b - a) * (m + 1) / double(n);
      const double da = d[m - 1], db = d[m + 1];
      if (std::min(da, db) < d[m] + 0.005) continue;
      found = true;
      // The true minimum of the segment, densely.
      double dense = INFINITY;
      for (int k = 0; k <= 400; ++k) dense = std::min(dense, d_at(qa + (qb - qa) * k / 400.0));
      Eigen::VectorXd q_min;
      const double refined =
          RefineSegmentMinDistance(model, data.get(), qa, da, qb, db, 16, &q_min);
      EXPECT_LT(refined, std::min(da, db) - 0.004) << "seed " << seed << " attempt " << attempt;
      EXPECT_NEAR(refined, dense, 1e-3) << "seed " << seed << " attempt " << attempt;
      EXPECT_NEAR(d_at(q_min), refined, 1e-9);
    }
  }
  ASSERT_TRUE(found) << "no dip between ticks found, seed " << seed;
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

std::string MutantPath(const std::string& file) {
  return std::string(APVERIFY_SCENARIO_DIR) + "/mutants/" + file;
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

// A robustness of rho whose violation (if rho <= 0) broke `m` at time t.
Robustness Rho(double rho, double t = 0.5, Margin m = Margin::kDistance) {
  Robustness r;
  r.rho = rho;
  if (rho <= 0) r.broken = m, r.violation_time = t;
  return r;
}

// A run that leaves a joint's range by more than kJointRangeTolerance is
// one the machine could not make: classified invalid whatever its rho, and
// never a violation. Here the turn joint has a stop 1000x softer than the
// default, and the full effort drives it about 1 rad (effort / k) past its
// upper limit.
TEST(Classify, RunOutsideAJointRangeIsInvalid) {
  model::RobotDescription d = M545();
  model::JointDescription* turn = nullptr;
  for (auto& j : d.joints)
    if (j.type != model::JointType::kFixed && !turn) turn = &j;
  ASSERT_NE(turn, nullptr);
  turn->stop_stiffness = turn->effort / 1.0;  // 1 rad under the full effort
  Scenario s = ShortScenario(2.0);
  s.method = Method::kNone;  // the nominal command alone, unlimited
  s.model = std::make_shared<const model::RobotModel>(d);
  s.q0[0] = turn->upper - 0.05;
  s.controller.torque_schedule = Trajectory(
      {0.0}, {(Eigen::VectorXd(5) << turn->effort, 0, 0, 0, 0).finished()}, Interpolation::kConstant);
  const SimulationResult r = Simulate(s);
  ASSERT_TRUE(r.completed) << r.failure;
  EXPECT_TRUE(r.left_joint_range);
  EXPECT_EQ(r.range_excursion_dof, 0);
  EXPECT_GT(r.max_range_excursion, 0.5);
  EXPECT_LT(r.max_range_excursion, 1.5);
  EXPECT_EQ(Classify(Rho(-1.0), r, s), Violation::kInvalid);
  EXPECT_EQ(Classify(Rho(+1.0), r, s), Violation::kInvalid);
  Evaluation e;
  e.robustness.rho = -1.0;
  e.classification = Violation::kInvalid;
  EXPECT_FALSE(e.violates());
  // The same run within its range classifies by rho, the method and the
  // preconditions.
  SimulationResult inside = r;
  inside.left_joint_range = false;
  EXPECT_EQ(Classify(Rho(-1.0), inside, s), Violation::kBaseline);
  Scenario plus = s;
  plus.method = Method::kApPlus;
  inside.saturated = false;
  EXPECT_EQ(Classify(Rho(+1.0), inside, plus), Violation::kNone);
  EXPECT_EQ(Classify(Rho(-1.0), inside, plus), Violation::kGuarantee);
  inside.saturated = true;
  inside.first_saturation_time = 0.1;  // before Rho's violation at 0.5 s
  EXPECT_EQ(Classify(Rho(-1.0), inside, plus), Violation::kAssumption);
}

// A start speed whose kinetic energy overflows (E_A = inf) makes the module
// command its safe command and flag a fault: the loop stops the run there,
// marks it, and the run is invalid (evidence of nothing), not a violation
// nor "numerical".
TEST(Classify, ModuleFaultMakesTheRunInvalid) {
  Scenario s = ShortScenario(0.5);
  s.qdot0[1] = 1e200;
  const SimulationResult r = Simulate(s);
  EXPECT_TRUE(r.module_fault);
  EXPECT_FALSE(r.completed);
  EXPECT_THAT(r.failure, ::testing::HasSubstr("safety module fault at t = 0"));
  EXPECT_EQ(Classify(Rho(-1.0), r, s), Violation::kInvalid);
  EXPECT_EQ(Classify(Rho(+1.0), r, s), Violation::kInvalid);
}

// The class is the cause at the violation: saturation after the violation
// did not cause it (guarantee), saturation at or before it did (assumption);
// a non-finite E_A or d* is numerical, never skipped; a start outside the
// safe set is the precondition's.
TEST(Classify, ByCauseAtTheViolation) {
  const Scenario s = ShortScenario(1.0);
  SimulationResult r;
  r.completed = true;
  r.saturated = true;
  r.first_saturation_time = 0.8;
  EXPECT_EQ(Classify(Rho(-0.1, 0.3), r, s), Violation::kGuarantee) << "saturated after";
  EXPECT_EQ(Classify(Rho(-0.1, 0.8), r, s), Violation::kAssumption) << "saturated at";
  EXPECT_EQ(Classify(Rho(-0.1, 0.9), r, s), Violation::kAssumption) << "saturated before";
  EXPECT_EQ(Classify(Rho(-0.1, 0.3), r, s, false), Violation::kPrecondition) << "start";
  Robustness nf = Rho(0.2);
  nf.non_finite_ticks = 1;
  EXPECT_EQ(Classify(nf, r, s), Violation::kNumerical) << "a non-finite tick";
}

// Runs on the M545 that break each margin, from the mutants' first uniform
// samples: the low-rate AP+ breaks the energy bound first (E_A >= V_c_hat,
// with d* > 0 then). With the bounded potential E_A reaches V_c_hat before
// d* reaches 0 whenever the robot moves, so the distance is named only
// where one tick finds both broken: no module and ticks 0.5 s apart (2 Hz).
TEST(Classify, EachMarginIsLabelled) {
  struct Case {
    const char* file;
    Method method;
    double rate;
    Margin expect;
  };
  for (const Case& c : {Case{"ap_plus_low_rate.yaml", Method::kApPlus, 0, Margin::kEnergy},
                        Case{"ap_baseline.yaml", Method::kNone, 2, Margin::kDistance}}) {
    Scenario s = LoadScenario(MutantPath(c.file));
    s.method = c.method;
    if (c.rate > 0) s.control_rate = c.rate;
    SearchSpace sp;
    sp.control_points = 3;
    sp.effort_fraction = 0.5;
    const InputMapping m(s, *s.model, sp);
    bool seen = false;
    for (int k = 0; k < 30 && !seen; ++k) {
      const Evaluation e =
          EvaluateInput(s, m, internal::UniformSample(m.dim(), DeriveSeed(1, k)));
      if (!e.violates()) continue;
      const Robustness& b = e.robustness;
      ASSERT_NE(b.broken, Margin::kNone) << c.file << " sample " << k;
      ASSERT_TRUE(std::isfinite(b.violation_time)) << c.file << " sample " << k;
      EXPECT_GE(b.violation_time, 0);
      EXPECT_LE(b.violation_time, s.duration);
      std::printf("%s sample %d: %s margin broke at %.4f s, rho %.4f, distance margin %.4f\n",
                  c.file, k, ToString(b.broken), b.violation_time, b.rho, b.distance_margin);
      if (b.broken != c.expect) continue;
      seen = true;
      if (c.expect == Margin::kEnergy) {
        EXPECT_LE(b.energy_margin, 0) << c.file;
        EXPECT_GE(b.max_energy, b.energy_bound) << c.file;
      } else {
        EXPECT_LE(b.distance_margin, 0) << c.file;
        EXPECT_LE(b.min_distance, 0) << c.file;
      }
    }
    EXPECT_TRUE(seen) << c.file << ": no sample of 30 broke the " << ToString(c.expect)
                      << " margin first";
  }
}

// A fixed start outside the safe start set (here E_A(0) far above V_c_hat:
// the turn joint at 2 rad/s) is no test of the guarantee: its violation is
// the precondition's, found through EvaluateInput's own check of the start.
TEST(Classify, FixedStartOutsideTheSafeSetIsPrecondition) {
  Scenario s = ShortScenario(0.2);
  s.qdot0[0] = 2.0;
  std::string why;
  ASSERT_FALSE(StartInSafeSet(s, s.q0, s.qdot0, &why));
  EXPECT_THAT(why, ::testing::HasSubstr("E_A = "));
  SearchSpace space;
  space.control_points = 1;
  const InputMapping m(s, *s.model, space);
  const Evaluation e = EvaluateInput(s, m, Eigen::VectorXd::Constant(m.dim(), 0.5));
  EXPECT_FALSE(e.start_in_safe_set);
  ASSERT_LE(e.robustness.rho, 0) << "E_A(0) above V_c_hat";
  EXPECT_EQ(e.robustness.violation_time, 0.0);
  EXPECT_EQ(e.classification, Violation::kPrecondition);
  // The default start (at rest, clear of contact) is inside.
  EXPECT_TRUE(StartInSafeSet(ShortScenario(0.2), s.q0, Eigen::VectorXd::Zero(5)));
}

// A run that comes within d0 has its local minima of d* refined between
// ticks; rho is the smaller of the two margins.
TEST(EvaluateInput, RefinesAndCombinesMargins) {
  const Scenario s = LoadScenario(MutantPath("ap_plus_energy_ceiling_above_bound.yaml"));
  const model::RobotModel& model = *s.model;
  SearchSpace space;
  space.control_points = 3;
  const InputMapping m(s, model, space);
  // The first of the random search's samples (seed 1) that comes within d0.
  Eigen::VectorXd x(m.dim());
  Evaluation e;
  for (int k = 0; k < 20; ++k) {
    std::mt19937_64 rng(DeriveSeed(1, k));
    std::uniform_real_distribution<double> u(0, 1);
    for (int i = 0; i < m.dim(); ++i) x[i] = u(rng);
    e = EvaluateInput(s, m, x);
    if (e.robustness.min_distance_ticks < s.params.ap_plus.d0) break;
  }
  const Robustness& r = e.robustness;
  ASSERT_LT(r.min_distance_ticks, s.params.ap_plus.d0) << "no sample of 20 came within d0";
  EXPECT_EQ(r.rho, std::min(r.energy_margin, r.distance_margin));
  EXPECT_GT(r.refinements, 0);
  EXPECT_LE(r.min_distance, r.min_distance_ticks);
  EXPECT_NEAR(r.distance_margin, r.min_distance / s.params.ap_plus.d0, 1e-12);
  EXPECT_EQ(r.q_at_min_distance.size(), 5);
  const Evaluation no_refine = EvaluateInput(s, m, x, 0, 0);
  EXPECT_EQ(no_refine.robustness.refinements, 0);
  EXPECT_EQ(no_refine.robustness.min_distance, r.min_distance_ticks);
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

// The start dims (search_start) cover the safe start set: every start x maps
// to has q within the joint limits, d* > d_end, V_A < E_A,max and E_A = T +
// V_A <= E_A,max (E_A = T + V_A of sec. 2.1, V_A of eq. 14); a kinetic-energy share of 0 starts at rest
// and of 1 on E_A = E_A,max exactly; a posture too close to the wheel is
// rejected, naming the rule.
TEST(InputMapping, StartStateCoversTheSafeStartSet) {
  const Scenario s = ShortScenario(1.0);
  const model::RobotModel& model = *s.model;
  SearchSpace space;
  space.control_points = 2;
  space.search_start = true;
  const InputMapping m(s, model, space);
  ASSERT_EQ(m.input_dim(), 10);
  ASSERT_EQ(m.start_dim(), 11);
  ASSERT_EQ(m.dim(), 21);
  const ApPlusParams& p = s.params.ap_plus;
  auto data = model.MakeData();
  model::Proximity prox = model.MakeProximity();
  Eigen::MatrixXd M;
  Eigen::VectorXd q0, qdot0;
  const uint64_t seed = 7;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  int feasible = 0, rejected = 0;
  for (int trial = 0; trial < 300; ++trial) {
    Eigen::VectorXd x(21);
    for (int j = 0; j < 21; ++j) x[j] = u(rng);
    std::string why;
    const double outside = m.StartState(x, model, data.get(), &q0, &qdot0, &why);
    model.SetState(q0, qdot0, data.get());
    model.CalcProximity(data.get(), 0.0, geometry::Backend::kFast, &prox);
    const double d = prox.closest.distance;
    for (int i = 0; i < 5; ++i) {
      EXPECT_GE(q0[i], model.lower_limits()[i]);
      EXPECT_LE(q0[i], model.upper_limits()[i]);
    }
    if (outside > 0) {
      ++rejected;
      EXPECT_TRUE(d <= p.d_end || p.alpha * (p.d0 - d) >= p.E_A_max) << "trial " << trial;
      EXPECT_THAT(why, testing::AnyOf(testing::HasSubstr("<= d_end"),
                                      testing::HasSubstr(">= E_A_max")));
      continue;
    }
    ++feasible;
    model.CalcMassMatrix(*data, &M);
    const double T = 0.5 * qdot0.dot(M * qdot0);
    const double V_A = std::max(0.0, p.alpha * (p.d0 - d));  // eq. (14) by hand
    EXPECT_GT(d, p.d_end) << "seed " << seed << " trial " << trial;
    EXPECT_LT(V_A, p.E_A_max) << "trial " << trial;
    EXPECT_LE(T + V_A, p.E_A_max) << "trial " << trial;
    // The share s = x[20] of the room E_A,max - V_A.
    EXPECT_NEAR(T, x[20] * (p.E_A_max - V_A), 1e-6 * p.E_A_max) << "trial " << trial;
  }
  EXPECT_GT(feasible, 100);
  EXPECT_GT(rejected, 0);  // the joint box reaches postures at the wheel
  // Rest and the ceiling, at the scenario's own posture mapped back into x.
  Eigen::VectorXd x = Eigen::VectorXd::Constant(21, 0.5);
  for (int i = 0; i < 5; ++i)
    x[10 + i] = (s.q0[i] - model.lower_limits()[i]) /
                (model.upper_limits()[i] - model.lower_limits()[i]);
  x[15] = 1.0;  // direction u = (1, 0, 0, 0, 0)
  for (int i = 16; i < 20; ++i) x[i] = 0.5;
  x[20] = 0.0;
  ASSERT_EQ(m.StartState(x, model, data.get(), &q0, &qdot0), 0.0);
  EXPECT_TRUE(q0.isApprox(s.q0, 1e-12));
  EXPECT_EQ(qdot0.norm(), 0.0);
  x[20] = 1.0;
  ASSERT_EQ(m.StartState(x, model, data.get(), &q0, &qdot0), 0.0);
  model.SetState(q0, qdot0, data.get());
  model.CalcMassMatrix(*data, &M);
  model.CalcProximity(data.get(), 0.0, geometry::Backend::kFast, &prox);
  const double V_A = std::max(0.0, p.alpha * (p.d0 - prox.closest.distance));
  EXPECT_NEAR(0.5 * qdot0.dot(M * qdot0) + V_A, p.E_A_max, 1e-6);
  EXPECT_GT(qdot0[0], 0.0);  // only the cabin turns
  EXPECT_EQ(qdot0.tail(4).norm(), 0.0);
  EXPECT_THROW(m.StartState(Eigen::VectorXd::Zero(3), model, data.get(), &q0, &qdot0),
               std::invalid_argument);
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

// The reference dims (search_reference) drive the scenario's own task-space
// PD controller: the box spans the waypoints widened by the radius, and the
// x that maps to the scenario's waypoints reproduces the scenario's own
// closed loop exactly. A torque-schedule scenario has no reference to search.
TEST(InputMapping, ReferenceSearchDrivesTheClosedLoopController) {
  Scenario s = LoadScenario(std::string(APVERIFY_SCENARIO_DIR) + "/m545_task_pd.yaml");
  s.duration = 1.5;
  s.integrator.type = IntegratorType::kEigenRkMerson;
  const model::RobotModel& model = *s.model;
  SearchSpace space;
  space.search_reference = true;
  space.reference_radius = 0.3;
  const InputMapping m(s, model, space);
  const auto& wp = s.controller.task_pd.reference.values();
  ASSERT_EQ(m.control_points(), 4);
  ASSERT_EQ(m.dim(), 12);
  // x (4.0 .. 4.9, -0.28, 0 .. 0.5) +- 0.3
  EXPECT_NEAR(m.lower()[0], 3.7, 1e-12);
  EXPECT_NEAR(m.upper()[0], 5.2, 1e-12);
  EXPECT_NEAR(m.lower()[1], -0.58, 1e-12);
  EXPECT_NEAR(m.upper()[2], 0.8, 1e-12);
  Eigen::VectorXd x(12);
  for (int k = 0; k < 4; ++k)
    for (int i = 0; i < 3; ++i)
      x[3 * k + i] = (wp[k][i] - m.lower()[i]) / (m.upper()[i] - m.lower()[i]);
  const auto points = m.ControlPoints(x);
  for (int k = 0; k < 4; ++k) EXPECT_TRUE(points[k].isApprox(wp[k], 1e-12)) << k;
  EXPECT_EQ(m.times(), s.controller.task_pd.reference.times());
  const Evaluation e = EvaluateInput(s, m, x, 0, 0);
  double own_min_d = INFINITY;
  SimulationOptions so;
  so.record_trace = false;
  so.on_tick = [&](const TraceRow& row) { own_min_d = std::min(own_min_d, row.diag.d_star); };
  const SimulationResult r = Simulate(s, so);
  ASSERT_TRUE(r.completed);
  EXPECT_EQ(e.robustness.min_distance_ticks, own_min_d);
  // Another reference moves the shovel elsewhere.
  const Evaluation e2 = EvaluateInput(s, m, Eigen::VectorXd::Constant(12, 0.9), 0, 0);
  EXPECT_TRUE(e2.completed);
  EXPECT_NE(e2.robustness.min_distance_ticks, own_min_d);
  SearchSpace bad = space;
  EXPECT_THROW(InputMapping(ShortScenario(1.0), model, bad), std::invalid_argument);
  bad.reference_radius = 0;
  EXPECT_THROW(InputMapping(s, model, bad), std::invalid_argument);
}

// The graded mutants are each falsified within a small budget by the
// benchmark's NLopt configuration (seeds of campaign runs that are quick);
// the replay at 10x tighter integrator accuracy reproduces rho within 0.01
// and its sign, and the exact tier confirms the distance at the critical
// configuration. The classes name the cause: AP's violations are "baseline"
// (the classic method has no guarantee), those of a law with parts switched
// off or with E_A,max >= V_c_hat are "precondition" (the method's premises
// are not met), the weak-actuator mutant's are "assumption" (saturated
// forces), and the rate mutants' (the law as specified, sampled) "guarantee".
struct MutantCase {
  const char* file;
  const char* optimizer;
  int run;       // campaign run: seed DeriveSeed(1, run)
  long budget;
  const char* classification;
};

void FalsifyAndReplay(const std::vector<MutantCase>& cases) {
  for (const MutantCase& c : cases) {
    const Scenario s = LoadScenario(MutantPath(c.file));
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
      {"ap_plus_low_rate.yaml", "random", 0, 5, "guarantee"},
  });
}

TEST(Falsify, GradedMutantsFalsifiedAndReplayed) {
  FalsifyAndReplay({
      {"ap_plus_energy_ceiling_above_bound.yaml", kBenchOptimizer, kCeilingRun, kCeilingBudget,
       "precondition"},
      {"ap_plus_moderate_rate.yaml", kBenchOptimizer, kRateRun, kRateBudget, "guarantee"},
      {"ap_plus_weak_actuators.yaml", kBenchOptimizer, kWeakRun, kWeakBudget, "assumption"},
  });
}

}  // namespace
}  // namespace apverify::analysis
