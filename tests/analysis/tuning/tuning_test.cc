// Reachability metrics and parameter tuning: hand-computed metric cases, the
// feasible projection's guarantees over random inputs, fits with known
// optima (inside the bounds, on a precondition, on a box), the tune
// config's errors, the fitted scenario file, and a small M545 fit followed
// by a falsification run.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <random>
#include <sstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "analysis/certification/certify_config.h"
#include "analysis/falsification/search.h"
#include "analysis/tuning/reachability.h"
#include "analysis/simulation/scenario.h"
#include "analysis/simulation/simulator.h"
#include "analysis/tuning/fit.h"
#include "analysis/tuning/params_yaml.h"
#include "analysis/tuning/tune_config.h"
#include "model/yaml_reader.h"

namespace apverify::analysis {
namespace {

using ::testing::HasSubstr;

const std::string kScenarioDir = APVERIFY_SCENARIO_DIR;

std::string AllMessages(const model::InputError& e) {
  std::string all;
  for (const auto& m : e.messages()) all += m + "\n";
  return all;
}

// Table 1: d_req = max(d_end, d0 - E_A,trans / alpha) = max(0.144, 0.8 - 0.48) = 0.32 m.
TEST(ReachabilityTest, RequiredDistanceHandComputed) {
  ApPlusParams p;
  EXPECT_NEAR(RequiredDistance(p), 0.32, 1e-12);
  p.E_A_trans = 7000;  // 0.8 - 0.7 = 0.1 < d_end
  EXPECT_NEAR(RequiredDistance(p), 0.144, 1e-12);
  EXPECT_DOUBLE_EQ(SmoothStep(0, 0.1), 0.5);
  EXPECT_NEAR(SmoothStep(0.2, 0.1) + SmoothStep(-0.2, 0.1), 1.0, 1e-15);
  EXPECT_NEAR(SmoothStep(0.2, 0.1), 1 / (1 + std::exp(-2.0)), 1e-15);
  EXPECT_GT(SmoothStep(-1000, 0.1), 0.0 - 1e-300);  // no overflow
}

// The softplus maximum of d_end and d0 - E_A,trans / alpha: equal arguments
// give the maximum plus w ln 2, distant ones the maximum.
TEST(ReachabilityTest, SmoothRequiredDistanceHandComputed) {
  ApPlusParams p;
  p.E_A_trans = 6560;  // 0.8 - 0.656 = 0.144 = d_end
  EXPECT_NEAR(SmoothRequiredDistance(p, 0.02), 0.144 + 0.02 * std::log(2.0), 1e-12);
  p.E_A_trans = 4800;  // b = 0.32, a = 0.144: 0.32 + 0.001 ln(1 + e^-176)
  EXPECT_NEAR(SmoothRequiredDistance(p, 0.001), 0.32, 1e-15);
  p.E_A_trans = 7800;  // b = 0.02 < a: 0.144 + 0.01 ln(1 + e^-12.4)
  EXPECT_NEAR(SmoothRequiredDistance(p, 0.01), 0.144 + 0.01 * std::log1p(std::exp(-12.4)), 1e-15);
  EXPECT_GE(SmoothRequiredDistance(p, 0.01), RequiredDistance(p));
}

// Metrics (a) and (b) on hand-made samples with Table 1 (d_req = 0.32 m).
TEST(ReachabilityTest, StaticAndSpeedBudgetHandComputed) {
  ReachabilitySetup s;
  s.statics.d_star = {0.1, 0.3, 0.5, 0.9};
  s.statics.voxel_max_d_star = {0.3, 0.9};
  // V_A(0.9) = 0: 4800 J left >= 100 J; V_A(0.4) = 4000 J: 800 J left < 1000 J.
  s.paths = {{PathSample{0.9, 100}, PathSample{0.4, 1000}}};
  s.widths.distance = 1e-4;
  s.widths.energy = 1e-3;
  const ReachabilityMetrics m = EvaluateReachability(s, ApPlusParams{});
  EXPECT_DOUBLE_EQ(m.Hard(Metric::kConfigAccess), 0.5);
  EXPECT_NEAR(m.Smooth(Metric::kConfigAccess), 0.5, 1e-6);
  EXPECT_DOUBLE_EQ(m.Hard(Metric::kPositionAccess), 0.5);
  EXPECT_DOUBLE_EQ(m.Hard(Metric::kSpeedBudget), 0.5);
  EXPECT_NEAR(m.Smooth(Metric::kSpeedBudget), 0.5, 1e-6);
  EXPECT_NEAR(m.min_speed_scale, std::sqrt(800.0 / 1000.0), 1e-12);
  EXPECT_TRUE(std::isnan(m.Hard(Metric::kDynamicReach)));  // no targets
  EXPECT_TRUE(std::isnan(m.Hard(Metric::kTrackingLag)));
}

// Seeded configuration sampling is reproducible and its voxels' largest d*
// are among the samples.
TEST(ReachabilityTest, SamplingIsSeeded) {
  const model::RobotModel model(model::LoadRobotDescription(model::BuiltinRobotPath()));
  const int shovel = model.description().FindBody("shovel");
  const Eigen::Vector3d p(0.35, -0.3, 0);
  const StaticSamples a = SampleConfigurations(model, shovel, p, 200, 0.5, 7);
  const StaticSamples b = SampleConfigurations(model, shovel, p, 200, 0.5, 7);
  const StaticSamples c = SampleConfigurations(model, shovel, p, 200, 0.5, 8);
  EXPECT_EQ(a.d_star, b.d_star);
  EXPECT_EQ(a.voxel_max_d_star, b.voxel_max_d_star);
  EXPECT_NE(a.d_star, c.d_star);
  ASSERT_EQ(a.d_star.size(), 200u);
  EXPECT_GT(a.voxel_max_d_star.size(), 1u);
  const double best = *std::max_element(a.d_star.begin(), a.d_star.end());
  EXPECT_EQ(*std::max_element(a.voxel_max_d_star.begin(), a.voxel_max_d_star.end()), best);
  EXPECT_THROW(SampleConfigurations(model, shovel, p, 0, 0.5, 7), std::invalid_argument);
}

TuningProblem AllFree() {
  TuningProblem p;
  p.free = {{TunedParam::kEAMax, 1000, 20000},   {TunedParam::kEATrans, 500, 20000},
            {TunedParam::kD0, 0.2, 2.0},         {TunedParam::kAlpha, 2000, 40000},
            {TunedParam::kKappa, 100, 10000},    {TunedParam::kDStart, 0.05, 0.5},
            {TunedParam::kDEnd, 0.02, 0.5},      {TunedParam::kFMax, 1000, 1e5},
            {TunedParam::kAMax, 0.5, 20}};
  p.objectives = {{Metric::kConfigAccess, 1, 1}};
  return p;
}

// The projection's output always meets the boxes and the preconditions
// (E_A,max <= alpha d0 - margin, E_A,trans <= E_A,max - gap, d_end <=
// d_start - gap) and leaves feasible points where they are.
TEST(TuningTest, ProjectionRespectsBoundsAndPreconditions) {
  const TuningProblem p = AllFree();
  for (uint64_t seed = 1; seed <= 300; ++seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(-0.5, 1.5);  // also outside the boxes
    Eigen::VectorXd v(9);
    for (int i = 0; i < 9; ++i) {
      const FreeParam& f = p.free[i];
      v[i] = f.lower + u(rng) * (f.upper - f.lower);
    }
    const ApPlusParams q = ProjectFeasible(p, v);
    const auto broken = CheckFeasible(p, q);
    ASSERT_TRUE(broken.empty()) << "seed " << seed << ": " << broken.front();
    // Idempotent: a feasible point is its own projection.
    Eigen::VectorXd w(9);
    for (int i = 0; i < 9; ++i) w[i] = GetParam(q, p.free[i].param);
    const ApPlusParams q2 = ProjectFeasible(p, w);
    for (int i = 0; i < 9; ++i)
      ASSERT_NEAR(GetParam(q2, p.free[i].param), w[i], 1e-9 * std::abs(w[i])) << "seed " << seed;
  }
}

// The sampled-data precondition as a constraint (issue 36): with hand-made
// maxima at V_c_hat = 8000 J and 100 Hz (tests/analysis/bounds/
// precondition_breakdown_test.cc: R = 312.623001 J per period above E_A,max,
// the limited command f_max v_q h = 1000 J), the peak <= 8000 - 80 J caps
// E_A,max at 7920 - 2 R = 7294.753998 J (B3) and, there, E_A,trans at
// E_A,max - 1000 = 6294.753998 J (B3 again: B2 would allow 6392.49 J). The
// parametrisation's top corner sits on both; every projection meets it.
TEST(TuningTest, TheSampledDataPreconditionConstrainsTheFit) {
  TuningProblem p;
  p.energy_margin = 100;
  p.energy_gap = 200;
  p.free = {{TunedParam::kEAMax, 5000, 7900}, {TunedParam::kEATrans, 3000, 7700}};
  p.objectives = {{Metric::kConfigAccess, 1, 1}};
  SampledDataMaxima m;
  m.computed = m.verified = true;
  m.energy = 8000;
  m.v_q = 2, m.v_d = 3, m.jacobian_lipschitz = 0.5, m.a_d = 10, m.a_q = 4, m.g_lipschitz = 100;
  m.free_power = 1e5;
  p.precondition_maxima = std::make_shared<const SampledDataMaxima>(m);
  p.precondition_rate = 100;
  p.precondition_margin = 80;
  const ApPlusParams top = FromFractions(p, Eigen::Vector2d(1, 1));
  EXPECT_NEAR(top.E_A_max, 7294.753998, 1e-5);
  EXPECT_NEAR(top.E_A_trans, 6294.753998, 1e-5);
  EXPECT_NEAR(PreconditionPeak(p, top), 7920, 1e-5);
  EXPECT_TRUE(CheckFeasible(p, top).empty()) << CheckFeasible(p, top).front();
  // Without the constraint the corner is the boxes' and eq. 11's.
  TuningProblem plain = p;
  plain.precondition_maxima = nullptr;
  EXPECT_DOUBLE_EQ(FromFractions(plain, Eigen::Vector2d(1, 1)).E_A_max, 7900);
  const std::vector<std::string> broken = CheckFeasible(p, FromFractions(plain, Eigen::Vector2d(1, 1)));
  ASSERT_FALSE(broken.empty());
  EXPECT_THAT(broken.front(), HasSubstr("the sampled-data precondition at 100 Hz"));
  for (uint64_t seed = 1; seed <= 100; ++seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(-0.5, 1.5);
    const Eigen::Vector2d v(5000 + u(rng) * 2900, 3000 + u(rng) * 4700);
    const ApPlusParams q = ProjectFeasible(p, v);
    const auto b = CheckFeasible(p, q);
    ASSERT_TRUE(b.empty()) << "seed " << seed << ": " << b.front();
    EXPECT_LE(PreconditionPeak(p, q), 7920 + 1e-6) << seed;
  }
}

// Hand-computed projections of single parameters (Table 1 elsewhere).
TEST(TuningTest, ProjectionHandComputed) {
  TuningProblem p;
  p.energy_margin = 500;
  p.energy_gap = 200;
  p.distance_gap = 0.02;
  p.free = {{TunedParam::kEAMax, 1000, 9000}};
  EXPECT_DOUBLE_EQ(ProjectFeasible(p, Eigen::VectorXd::Constant(1, 9000)).E_A_max, 7500);
  p.free = {{TunedParam::kEATrans, 1000, 9000}};
  EXPECT_DOUBLE_EQ(ProjectFeasible(p, Eigen::VectorXd::Constant(1, 7400)).E_A_trans, 6600);
  EXPECT_DOUBLE_EQ(ProjectFeasible(p, Eigen::VectorXd::Constant(1, 10)).E_A_trans, 1000);
  p.free = {{TunedParam::kDEnd, 0.01, 0.5}};
  EXPECT_DOUBLE_EQ(ProjectFeasible(p, Eigen::VectorXd::Constant(1, 0.25)).d_end, 0.18);
  // alpha free, E_A,max fixed at 6800: alpha d0 >= 7300 J, so alpha >= 9125 N.
  p.free = {{TunedParam::kAlpha, 1000, 50000}};
  EXPECT_DOUBLE_EQ(ProjectFeasible(p, Eigen::VectorXd::Constant(1, 5000)).alpha, 9125);
}

// The fit's variables: every s in [0, 1]^9 is feasible, and ToFractions
// inverts FromFractions.
TEST(TuningTest, FractionsAreFeasibleAndInvertible) {
  const TuningProblem p = AllFree();
  for (uint64_t seed = 1; seed <= 300; ++seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    Eigen::VectorXd s(9);
    for (int i = 0; i < 9; ++i) s[i] = u(rng);
    const ApPlusParams q = FromFractions(p, s);
    const auto broken = CheckFeasible(p, q);
    ASSERT_TRUE(broken.empty()) << "seed " << seed << ": " << broken.front();
    const ApPlusParams q2 = FromFractions(p, ToFractions(p, q));
    for (int i = 0; i < 9; ++i)
      ASSERT_NEAR(GetParam(q2, p.free[i].param), GetParam(q, p.free[i].param),
                  1e-9 * std::abs(GetParam(q, p.free[i].param)))
          << "seed " << seed;
  }
}

// Hand-computed: E_A,max in [5000, min(7500, 8000 - 500)], E_A,trans in
// [3000, min(7300, E_A,max - 200)], d_end in [0.05, min(0.18, 0.2 - 0.02)].
TEST(TuningTest, FractionsHandComputed) {
  TuningProblem p;
  p.free = {{TunedParam::kEAMax, 5000, 7500},
            {TunedParam::kEATrans, 3000, 7300},
            {TunedParam::kDEnd, 0.05, 0.18}};
  ApPlusParams q = FromFractions(p, Eigen::Vector3d(1, 1, 1));
  EXPECT_DOUBLE_EQ(q.E_A_max, 7500);
  EXPECT_DOUBLE_EQ(q.E_A_trans, 7300);
  EXPECT_DOUBLE_EQ(q.d_end, 0.18);
  q = FromFractions(p, Eigen::Vector3d(0.5, 0.5, 0));
  EXPECT_DOUBLE_EQ(q.E_A_max, 6250);
  EXPECT_DOUBLE_EQ(q.E_A_trans, 3000 + 0.5 * (6050 - 3000));  // follows E_A,max
  EXPECT_DOUBLE_EQ(q.d_end, 0.05);
  // Table 1 sits at E_A,max 6800 = 5000 + 0.72 * 2500, E_A,trans 4800 =
  // 3000 + 0.5 * (6600 - 3000).
  const Eigen::VectorXd s = ToFractions(p, ApPlusParams{});
  EXPECT_NEAR(s[0], 0.72, 1e-12);
  EXPECT_NEAR(s[1], 0.5, 1e-12);
  EXPECT_NEAR(s[2], (0.144 - 0.05) / 0.13, 1e-12);
}

// A fit with a known interior optimum: the metric peaks at E_A,trans = 5500 J.
TEST(TuningTest, FitsKnownInteriorOptimum) {
  TuningProblem p;
  p.free = {{TunedParam::kEATrans, 1000, 6500}};
  p.objectives = {{Metric::kConfigAccess, 1.0, 1.0}};
  const MetricFunction f = [](Metric, const ApPlusParams& q) {
    const double z = (q.E_A_trans - 5500) / 1000;
    return std::exp(-z * z);
  };
  const TuneResult r = Tune(p, f);
  EXPECT_TRUE(r.usable) << r.termination;
  EXPECT_TRUE(r.converged) << r.termination;
  EXPECT_NEAR(r.fitted.E_A_trans, 5500, 1.0) << r.brief_report;
  EXPECT_LT(r.final_cost, r.initial_cost);
  EXPECT_GT(r.evaluations, 2);
  EXPECT_THAT(r.full_report, HasSubstr("Solver Summary"));
}

// The real static metric on synthetic samples: d* spread evenly over [0, 1]
// m, target fraction 0.75, so d_req = 0.25 m = d0 - E_A,trans / alpha and
// E_A,trans = (0.8 - 0.25) 10000 = 5500 J.
TEST(TuningTest, FitsStaticAccessToKnownThreshold) {
  ReachabilitySetup s;
  for (int i = 0; i <= 2000; ++i) s.statics.d_star.push_back(i / 2000.0);
  s.widths.distance = 0.005;
  TuningProblem p;
  p.free = {{TunedParam::kEATrans, 1000, 6500}};
  p.objectives = {{Metric::kConfigAccess, 0.75, 1.0}};
  const MetricFunction f = [&](Metric m, const ApPlusParams& q) {
    return EvaluateReachability(s, q, {m}).Smooth(m);
  };
  const TuneResult r = Tune(p, f);
  EXPECT_NEAR(r.fitted.E_A_trans, 5500, 10.0) << r.brief_report;
  EXPECT_NEAR(EvaluateReachability(s, r.fitted).Hard(Metric::kConfigAccess), 0.75, 0.002);
}

// Optima beyond a precondition or a box end on it, never past it.
TEST(TuningTest, OptimumOutsideLandsOnTheBound) {
  TuningProblem p;
  p.free = {{TunedParam::kEATrans, 1000, 9000}};  // E_A,max = 6800 fixed, gap 200
  p.objectives = {{Metric::kConfigAccess, 1.0, 1.0}};
  const MetricFunction wants_7000 = [](Metric, const ApPlusParams& q) {
    const double z = (q.E_A_trans - 7000) / 1000;
    return std::exp(-z * z);
  };
  TuneResult r = Tune(p, wants_7000);
  EXPECT_NEAR(r.fitted.E_A_trans, 6600, 1e-6) << r.brief_report;
  EXPECT_TRUE(r.converged) << r.termination;
  EXPECT_TRUE(CheckFeasible(p, r.fitted).empty());

  p.free = {{TunedParam::kDEnd, 0.1, 0.18}};
  const MetricFunction wants_005 = [](Metric, const ApPlusParams& q) {
    return -std::abs(q.d_end - 0.05);
  };
  p.objectives = {{Metric::kConfigAccess, 0.0, 1.0}};
  r = Tune(p, wants_005);
  EXPECT_NEAR(r.fitted.d_end, 0.1, 1e-9) << r.brief_report;
}

// The problem's own rules name the field.
TEST(TuningTest, InvalidProblemIsRejected) {
  TuningProblem p;
  EXPECT_THAT(ValidateProblem(p), testing::Contains(HasSubstr("free")));
  p.free = {{TunedParam::kEATrans, 5000, 4000}};
  p.objectives = {{Metric::kConfigAccess, 1, -1}};
  p.energy_margin = 0;
  const auto m = ValidateProblem(p);
  EXPECT_THAT(m, testing::Contains(HasSubstr("E_A_trans.upper = 4000")));
  EXPECT_THAT(m, testing::Contains(HasSubstr("weight = -1")));
  EXPECT_THAT(m, testing::Contains(HasSubstr("energy_margin = 0")));
  EXPECT_THROW(Tune(p, [](Metric, const ApPlusParams&) { return 0.0; }), std::invalid_argument);
}

std::string Config(const std::string& body) {
  return "base: " + kScenarioDir + "/exp2_narrow_passage.yaml\n" + body;
}

// Bad configs: every problem reported at once, with file:line:col and key.
TEST(TuneConfigTest, ErrorsNameFileLineKeyAndRule) {
  const std::string text = Config(
      "parameters:\n"
      "  E_A_trans: {lower: 5000, upper: 4000}\n"
      "  gamma: {lower: 2, upper: 9}\n"
      "objectives:\n"
      "  - {metric: reach_everything, target: 1}\n"
      "  - {metric: dynamic_reach, weight: -2}\n"
      "static: {samples: 0}\n"
      "falsify: {scenario: " + kScenarioDir + "/mutants/ap_plus_control.yaml, budget: 0}\n"
      "typo: 1\n");
  try {
    ParseTuneConfig("bad.yaml", text);
    FAIL() << "no error";
  } catch (const model::InputError& e) {
    const std::string all = AllMessages(e);
    EXPECT_THAT(all, HasSubstr("bad.yaml:3:"));
    EXPECT_THAT(all, HasSubstr("parameters.E_A_trans.upper = 4000; must be > lower (5000)"));
    EXPECT_THAT(all, HasSubstr("parameters.gamma = gamma; unknown parameter"));
    EXPECT_THAT(all, HasSubstr("objectives[0].metric = reach_everything"));
    EXPECT_THAT(all, HasSubstr("objectives[1].weight = -2; must be > 0"));
    EXPECT_THAT(all, HasSubstr("objectives[1].metric = dynamic_reach; needs targets"));
    EXPECT_THAT(all, HasSubstr("static.samples = 0"));
    EXPECT_THAT(all, HasSubstr("falsify.budget = 0"));
    EXPECT_THAT(all, HasSubstr("typo"));
  }
  // A scenario with errors is named, and its own messages follow.
  try {
    ParseTuneConfig("bad.yaml", "base: /nonexistent/x.yaml\nparameters: {d_end: {lower: 0.1, "
                                "upper: 0.19}}\nobjectives: [{metric: config_access}]\n"
                                "falsify: {scenario: /nonexistent/y.yaml}\n");
    FAIL() << "no error";
  } catch (const model::InputError& e) {
    const std::string all = AllMessages(e);
    EXPECT_THAT(all, HasSubstr("base = /nonexistent/x.yaml; the scenario"));
    EXPECT_THAT(all, HasSubstr("falsify.scenario = /nonexistent/y.yaml"));
    EXPECT_THAT(all, HasSubstr("cannot open the file"));
  }
  // Bounds that no point meets: d_end >= 0.3 with d_start = 0.2.
  try {
    ParseTuneConfig("bad.yaml", Config("parameters: {d_end: {lower: 0.3, upper: 0.4}}\n"
                                       "objectives: [{metric: config_access}]\n"
                                       "falsify: {scenario: " + kScenarioDir +
                                       "/mutants/ap_plus_control.yaml}\n"));
    FAIL() << "no error";
  } catch (const model::InputError& e) {
    EXPECT_THAT(AllMessages(e), HasSubstr("no parameters within the bounds meet"));
  }
}

// The shipped config loads.
TEST(TuneConfigTest, ShippedConfigLoads) {
  const TuneConfig c = LoadTuneConfig(kScenarioDir + "/tune/m545_tune.yaml");
  EXPECT_FALSE(c.problem.free.empty());
  EXPECT_FALSE(c.problem.objectives.empty());
  EXPECT_FALSE(c.targets.empty());
  EXPECT_GE(c.falsify.options.budget, 1);
  const TuneConfig d = LoadTuneConfig(kScenarioDir + "/tune/m545_tune_dynamic.yaml");
  EXPECT_TRUE(IsSimulated(d.problem.objectives.front().metric));
  EXPECT_EQ(PlantName(d.plant), "eigen-rk-merson");
  EXPECT_EQ(d.threads, 2);
  EXPECT_EQ(d.falsify.options.threads, 2);
}

// The tuning's simulations run on the configured plant; the falsification
// keeps its scenario's. Bad plant and thread settings are named.
TEST(TuneConfigTest, PlantAndThreads) {
  const std::string body =
      "parameters: {d_end: {lower: 0.1, upper: 0.18}}\n"
      "objectives: [{metric: dynamic_reach}]\n"
      "static: {samples: 10}\n"
      "targets: [{scenario: " + kScenarioDir + "/exp2_narrow_passage.yaml, duration: 0.05}]\n"
      "lag: [{scenario: " + kScenarioDir + "/exp3_scratching.yaml, duration: 0.05}]\n"
      "falsify: {scenario: " + kScenarioDir + "/mutants/ap_plus_control.yaml}\n";
  TuneConfig c = ParseTuneConfig("t.yaml", Config(body));
  EXPECT_EQ(PlantName(c.plant), "eigen-rk-merson");
  ReachabilitySetup s = BuildReachabilitySetup(c);
  EXPECT_STREQ(ToString(s.targets[0].scenario.integrator.type), "eigen-rk-merson");
  EXPECT_STREQ(ToString(s.lags[0].scenario.integrator.type), "eigen-rk-merson");
  EXPECT_STREQ(ToString(c.falsify.scenario.integrator.type), "rk-merson");
  c = ParseTuneConfig("t.yaml", Config(body + "solver: {plant: scenario}\n"));
  s = BuildReachabilitySetup(c);
  EXPECT_STREQ(ToString(s.targets[0].scenario.integrator.type), "rk-merson");
  try {
    ParseTuneConfig("t.yaml", Config(body + "solver: {plant: simbody, threads: 0}\n"));
    FAIL() << "no error";
  } catch (const model::InputError& e) {
    const std::string all = AllMessages(e);
    EXPECT_THAT(all, HasSubstr("t.yaml:8:"));
    EXPECT_THAT(all, HasSubstr("solver.plant = simbody; must be eigen-rk-merson, eigen-rk4"));
    EXPECT_THAT(all, HasSubstr("solver.threads = 0; must be >= 1"));
  }
}

// The fitted scenario file reads back with the fitted parameters.
TEST(TuneConfigTest, FittedScenarioRoundTrips) {
  ApPlusParams p;
  p.E_A_trans = 5123.25;
  p.E_A_max = 7012.5;
  p.d_end = 0.101;
  const std::string base = kScenarioDir + "/exp2_narrow_passage.yaml";
  const std::string text = ScenarioWithParamsYaml(base, p, "fitted\nby a test");
  EXPECT_EQ(text.rfind("# fitted\n# by a test\n", 0), 0u);
  const Scenario s = ParseScenario(kScenarioDir + "/fitted.yaml", text);
  EXPECT_EQ(s.method, Method::kApPlus);
  EXPECT_DOUBLE_EQ(s.params.ap_plus.E_A_trans, 5123.25);
  EXPECT_DOUBLE_EQ(s.params.ap_plus.E_A_max, 7012.5);
  EXPECT_DOUBLE_EQ(s.params.ap_plus.d_end, 0.101);
  EXPECT_DOUBLE_EQ(s.params.ap_plus.alpha, 10000);
  EXPECT_EQ(s.name, "exp2_narrow_passage_tuned");
  const Scenario original = LoadScenario(base);
  EXPECT_EQ(s.q0, original.q0);
  EXPECT_EQ(s.duration, original.duration);
}

// On the M545, a small static fit (position accessibility, E_A,trans and
// d_end) improves the metric over Table 1, keeps the preconditions, and a
// short falsification run with the fitted parameters finds no violation.
TEST(TuningM545Test, StaticFitImprovesAndHolds) {
  const TuneConfig c = ParseTuneConfig(
      kScenarioDir + "/tune/test.yaml",
      Config("seed: 3\n"
             "parameters:\n"
             "  E_A_trans: {lower: 3000, upper: 7000}\n"
             "  d_end: {lower: 0.08, upper: 0.18}\n"
             "objectives: [{metric: position_access, target: 1.0, weight: 1.0}]\n"
             "static: {samples: 400, voxel: 0.5}\n"
             "solver: {max_iterations: 10}\n"
             "falsify: {scenario: " + kScenarioDir + "/mutants/ap_plus_control.yaml, budget: 4}\n"));
  const ReachabilitySetup setup = BuildReachabilitySetup(c);
  const MetricFunction f = [&](Metric m, const ApPlusParams& q) {
    return EvaluateReachability(setup, q, {m}).Smooth(m);
  };
  const TuneResult r = Tune(c.problem, f);
  EXPECT_TRUE(r.converged) << r.termination;
  EXPECT_LE(r.iterations, 10);
  const auto before = EvaluateReachability(setup, ApPlusParams{});
  const auto after = EvaluateReachability(setup, r.fitted);
  EXPECT_GT(after.Hard(Metric::kPositionAccess), before.Hard(Metric::kPositionAccess))
      << r.brief_report;
  EXPECT_TRUE(CheckFeasible(c.problem, r.fitted).empty());
  EXPECT_TRUE(r.fitted.Warnings().empty());
  Scenario s = c.falsify.scenario;
  s.params.ap_plus = r.fitted;
  const FalsifierResult fr = Falsify(s, c.falsify.options);
  EXPECT_FALSE(fr.falsified) << "rho " << fr.best.robustness.rho;
  EXPECT_EQ(fr.simulations, 4);
}

// A small M545 case of the simulated metrics on the fast plant: experiment 2
// (target 1.75 m in the passage), 9 s. With Table 1 AP+ gets there (final
// error about 1 mm, tolerance 10 mm); with the energy held low
// (E_A,trans = 3000 J, E_A,max = 3500 J) the module slows the arm and it is
// about 0.19 m short at 9 s: missed. (A target deeper in the passage, 1.60 m,
// lies beyond the dipper's lower end stop, -1.1 rad: unreachable with any
// parameters, the end stops hold the joints in range.) The metric's figures are
// those of the run itself (final error against the tolerance, the logistic
// step of width error * tolerance); the lag case (experiment 3, 4 s) counts
// the trace's samples above its tolerance.
TEST(TuningM545Test, DynamicMetricOnFastPlant) {
  const TuneConfig c = ParseTuneConfig(
      kScenarioDir + "/tune/test.yaml",
      Config("parameters: {E_A_trans: {lower: 3000, upper: 7300}, "
             "E_A_max: {lower: 3500, upper: 7500}}\n"
             "objectives: [{metric: dynamic_reach}, {metric: tracking_lag, weight: 0.1}]\n"
             "static: {samples: 10}\n"
             "targets: [{name: passage_1.75, scenario: " + kScenarioDir +
             "/exp2_narrow_passage.yaml, p: [1.75, 0.0, -0.45], duration: 9, tolerance: 0.01}]\n"
             "lag: [{scenario: " + kScenarioDir + "/exp3_scratching.yaml, duration: 4, "
             "tolerance: 0.05}]\n"
             "smoothing: {error: 0.5}\n"
             "falsify: {scenario: " + kScenarioDir + "/mutants/ap_plus_control.yaml}\n"));
  const ReachabilitySetup setup = BuildReachabilitySetup(c);
  ApPlusParams low;
  low.E_A_trans = 3000;
  low.E_A_max = 3500;
  for (const ApPlusParams& p : {ApPlusParams{}, low}) {
    const ReachabilityMetrics m = EvaluateReachability(setup, p);
    Scenario s = setup.targets[0].scenario;
    s.params.ap_plus = p;
    SimulationOptions no_trace;
    no_trace.record_trace = false;
    const SimulationResult r = Simulate(s, no_trace);
    ASSERT_TRUE(r.completed);
    EXPECT_EQ(m.Hard(Metric::kDynamicReach), r.final_tracking_error <= 0.01 ? 1.0 : 0.0);
    EXPECT_EQ(m.Smooth(Metric::kDynamicReach), SmoothStep(0.01 - r.final_tracking_error, 0.005));
    Scenario l = setup.lags[0].scenario;
    l.params.ap_plus = p;
    const SimulationResult lr = Simulate(l);
    // Each row holds until the next one; the last (t = duration) adds nothing.
    double lag = 0;
    for (size_t i = 0; i + 1 < lr.trace.size(); ++i)
      lag += lr.trace[i].tracking_error > 0.05 ? lr.trace[i + 1].t - lr.trace[i].t : 0;
    EXPECT_NEAR(m.Hard(Metric::kTrackingLag), lag, 1e-12);
    EXPECT_EQ(m.simulations, 2);
  }
  EXPECT_EQ(EvaluateReachability(setup, ApPlusParams{}).Hard(Metric::kDynamicReach), 1.0);
  EXPECT_EQ(EvaluateReachability(setup, low).Hard(Metric::kDynamicReach), 0.0);
}

// The batch evaluator gives the same figures bit for bit with 1 and 2
// threads, and as EvaluateReachability; a repeated point comes from the cache.
TEST(TuningM545Test, ThreadedEvaluationIsBitIdentical) {
  const TuneConfig c = ParseTuneConfig(
      kScenarioDir + "/tune/test.yaml",
      Config("parameters: {d_end: {lower: 0.05, upper: 0.18}}\n"
             "objectives: [{metric: dynamic_reach}]\n"
             "static: {samples: 50}\n"
             "paths: [" + kScenarioDir + "/exp2_narrow_passage.yaml]\n"
             "targets:\n"
             "  - {scenario: " + kScenarioDir + "/exp2_narrow_passage.yaml, duration: 2.5}\n"
             "  - {scenario: " + kScenarioDir + "/exp2_narrow_passage.yaml, p: [1.6, 0, -0.45], "
             "duration: 2}\n"
             "lag: [{scenario: " + kScenarioDir + "/exp3_scratching.yaml, duration: 2.5, "
             "tolerance: 0.005}]\n"
             "falsify: {scenario: " + kScenarioDir + "/mutants/ap_plus_control.yaml}\n"));
  ReachabilitySetup setup = BuildReachabilitySetup(c);
  std::vector<MetricRequest> batch;
  for (double d_end : {0.06, 0.12, 0.18}) {
    ApPlusParams p;
    p.d_end = d_end;
    p.E_A_trans = 3000 + 10000 * d_end;
    batch.push_back({p, {}});
  }
  batch.push_back(batch[1]);  // a repeat within the batch
  setup.threads = 1;
  ReachabilityEvaluator one(setup);
  setup.threads = 2;
  ReachabilityEvaluator two(setup);
  const auto a = one.Evaluate(batch);
  const auto b = two.Evaluate(batch);
  EXPECT_EQ(one.simulations_run(), 9);  // 3 distinct points x 3 runs
  EXPECT_EQ(one.cache_hits(), 3);
  ASSERT_EQ(a.size(), 4u);
  for (size_t k = 0; k < a.size(); ++k) {
    const ReachabilityMetrics direct = EvaluateReachability(setup, batch[k].params);
    for (int i = 0; i < kNumMetrics; ++i) {
      EXPECT_EQ(a[k].hard[i], b[k].hard[i]) << k << " " << i;
      EXPECT_EQ(a[k].smooth[i], b[k].smooth[i]) << k << " " << i;
      EXPECT_EQ(a[k].smooth[i], direct.smooth[i]) << k << " " << i;
      EXPECT_FALSE(std::isnan(a[k].smooth[i])) << k << " " << i;
    }
  }
  // The lag differs between the points (the metric sees the parameters).
  EXPECT_NE(a[0].smooth[4], a[2].smooth[4]);
  const auto again = two.Evaluate(batch);
  EXPECT_EQ(two.simulations_run(), 9);
  EXPECT_EQ(again[2].smooth[3], b[2].smooth[3]);
}

}  // namespace
}  // namespace apverify::analysis

namespace apverify::analysis {
namespace {

// The fitted parameters as a certification config that certify and check
// read: every scenario of the shipped config, the method replaced.
TEST(TuneOutputs, FittedCertifyConfigLoadsWithTheFittedParameters) {
  ApPlusParams p;
  p.E_A_trans = 7300;
  p.E_A_max = 7500;
  p.d_end = 0.05;
  const std::string text = CertifyConfigWithParamsYaml(
      std::string(APVERIFY_SCENARIO_DIR) + "/certify/m545_ap_plus.yaml", p, "fitted\nfor a test");
  EXPECT_EQ(text.rfind("# fitted\n# for a test\n", 0), 0u);
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / "apverify_tune_certify_test";
  std::filesystem::create_directories(dir);
  const std::filesystem::path file = dir / "fitted_certify.yaml";  // elsewhere: paths absolute
  std::ofstream(file) << text;
  const CertifyConfig c = LoadCertifyConfig(file.string());
  EXPECT_EQ(c.name, "m545_ap_plus_tuned");
  EXPECT_EQ(c.method, Method::kApPlus);
  EXPECT_TRUE(c.warnings.empty());
  ASSERT_EQ(c.scenarios.size(), 4u);
  for (const Scenario& s : c.scenarios) {
    EXPECT_DOUBLE_EQ(s.params.ap_plus.E_A_max, 7500);
    EXPECT_DOUBLE_EQ(s.params.ap_plus.E_A_trans, 7300);
    EXPECT_DOUBLE_EQ(s.params.ap_plus.d_end, 0.05);
  }
  EXPECT_DOUBLE_EQ(c.falsification.scenarios.at(0).params.ap_plus.E_A_max, 7500);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace apverify::analysis
