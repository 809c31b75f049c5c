// The invariant monitor against hand-computed tick sequences and on real M545
// runs, the exact certification of a closest approach, and the
// certification config's loader.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "analysis/certification/certify_config.h"
#include "analysis/certification/evidence.h"
#include "tests/support/evidence_fixture.h"
#include "analysis/certification/invariants.h"
#include "analysis/simulation/scenario.h"
#include "analysis/simulation/simulator.h"
#include "model/file_hash.h"
#include "model/yaml_reader.h"

namespace apverify::analysis {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

const std::string kScenarios = APVERIFY_SCENARIO_DIR;

TraceRow Row(double t, double E_A, double d_star, double f_o_L = 0) {
  TraceRow r;
  r.t = t;
  r.diag.E_A = E_A;
  r.diag.d_star = d_star;
  r.diag.f_o_L_norm = f_o_L;
  return r;
}

const InvariantResult& Find(const std::vector<InvariantResult>& v, const std::string& id) {
  for (const auto& r : v)
    if (r.id == id) return r;
  ADD_FAILURE() << "no invariant " << id;
  return v.front();
}

SimulationResult Completed() {
  SimulationResult r;
  r.completed = true;
  r.ticks = 4;
  return r;
}

// Table 1: E_A,max = 6800 J, V_c_hat = alpha d0 = 8000 J; tolerance 1e-4 of
// V_c_hat = 0.8 J per tick.
TEST(InvariantMonitor, HandComputedSequenceThatHolds) {
  InvariantMonitor m(Method::kApPlus, SafetyParams{});
  m.Observe(Row(0.000, 7500, 0.50));        // above E_A,max, f_o^L = 0
  m.Observe(Row(0.001, 7400, 0.40));        // falls by 100 J
  m.Observe(Row(0.002, 7400.5, 0.30));      // rises by 0.5 J <= 0.8 J
  m.Observe(Row(0.003, 6000, 0.20, 123.0)); // below E_A,max: f_o^L may be anything
  const auto r = m.Finish(Completed());
  ASSERT_EQ(r.size(), InvariantIds().size());
  EXPECT_EQ(Find(r, "energy_bound").verdict, Verdict::kPass);
  EXPECT_DOUBLE_EQ(Find(r, "energy_bound").worst, 7500);
  EXPECT_EQ(Find(r, "no_collision").verdict, Verdict::kPass);
  EXPECT_DOUBLE_EQ(Find(r, "no_collision").worst, 0.20);
  const InvariantResult& dis = Find(r, "dissipation");
  EXPECT_EQ(dis.verdict, Verdict::kPass);
  EXPECT_EQ(dis.ticks_checked, 3);          // the steps out of ticks 0, 1, 2
  EXPECT_NEAR(dis.worst, 0.5, 1e-9);
  EXPECT_DOUBLE_EQ(dis.limit, 0.8);
  EXPECT_DOUBLE_EQ(dis.time, 0.002);
  const InvariantResult& lim = Find(r, "limiting");
  EXPECT_EQ(lim.verdict, Verdict::kPass);
  EXPECT_EQ(lim.ticks_checked, 3);
  EXPECT_EQ(Find(r, "feasible_forces").verdict, Verdict::kPass);
  EXPECT_EQ(Find(r, "completed").verdict, Verdict::kPass);
}

// A rise above E_A,max in a period where an end stop acted (q beyond its
// range at either tick) is outside premise S1, whose stop energy E_A does not
// count: not judged, and said so; a rise without a stop still fails. With
// every period above E_A,max at a stop, the check is outside the premise.
TEST(InvariantMonitor, DissipationWithAnEndStopEngagedIsOutsideThePremise) {
  const auto stop = [](TraceRow r, double excursion) {
    r.range_excursion = excursion;
    return r;
  };
  InvariantMonitor m(Method::kApPlus, SafetyParams{});
  m.Observe(Row(0.000, 7000, 0.30));
  m.Observe(stop(Row(0.001, 7010, 0.30), 0.002));  // +10 J, the stop engaged: not judged
  m.Observe(Row(0.002, 7015, 0.30));               // +5 J, released in the period: not judged
  m.Observe(Row(0.003, 7015.5, 0.30));             // +0.5 J <= 0.8 J: judged, holds
  auto r = m.Finish(Completed());
  const InvariantResult& dis = Find(r, "dissipation");
  EXPECT_EQ(dis.verdict, Verdict::kPass) << dis.detail;
  EXPECT_EQ(dis.ticks_checked, 1);
  EXPECT_NEAR(dis.worst, 0.5, 1e-9);
  EXPECT_THAT(dis.detail, HasSubstr("2 period(s) above E_A,max with an end stop engaged not judged"));
  EXPECT_THAT(dis.detail, HasSubstr("exceeds its tolerance by 9.2 J"));
  EXPECT_EQ(m.periods_above_ceiling(), 3);  // S4 counts every period

  InvariantMonitor only(Method::kApPlus, SafetyParams{});
  only.Observe(Row(0.000, 7000, 0.30));
  only.Observe(stop(Row(0.001, 7010, 0.30), 0.002));
  r = only.Finish(Completed());
  EXPECT_EQ(Find(r, "dissipation").verdict, Verdict::kOutsidePremise);
  EXPECT_THAT(Find(r, "dissipation").detail, HasSubstr("outside the premise S1"));

  InvariantMonitor free(Method::kApPlus, SafetyParams{});
  free.Observe(Row(0.000, 7000, 0.30));
  free.Observe(Row(0.001, 7010, 0.30));  // no stop: +10 J > 0.8 J fails
  r = free.Finish(Completed());
  EXPECT_EQ(Find(r, "dissipation").verdict, Verdict::kFail);
}

TEST(InvariantMonitor, EachViolationIsCaughtWithItsWorstValueAndTime) {
  InvariantMonitor m(Method::kApPlus, SafetyParams{});
  m.Observe(Row(0.0, 7000, 0.30));
  m.Observe(Row(0.1, 7002, 0.10, 5.0));  // rises 2 J > 0.8 J; f_o^L = 5 above E_A,max
  m.Observe(Row(0.2, 8000, 0.00));       // E_A = V_c_hat is not < V_c_hat; contact
  SimulationResult res = Completed();
  res.saturated = true;
  res.max_saturation_ratio = 1.7;
  res.completed = false;
  res.failure = "integrator failed";
  const auto r = m.Finish(res);
  EXPECT_EQ(Find(r, "energy_bound").verdict, Verdict::kFail);
  EXPECT_DOUBLE_EQ(Find(r, "energy_bound").time, 0.2);
  EXPECT_EQ(Find(r, "no_collision").verdict, Verdict::kFail);
  const InvariantResult& dis = Find(r, "dissipation");
  EXPECT_EQ(dis.verdict, Verdict::kFail);
  EXPECT_NEAR(dis.worst, 998, 1e-9);      // 7002 -> 8000
  EXPECT_DOUBLE_EQ(dis.time, 0.2);
  const InvariantResult& lim = Find(r, "limiting");
  EXPECT_EQ(lim.verdict, Verdict::kFail);
  EXPECT_DOUBLE_EQ(lim.worst, 5.0);
  EXPECT_DOUBLE_EQ(lim.time, 0.1);
  EXPECT_EQ(Find(r, "feasible_forces").verdict, Verdict::kFail);
  EXPECT_DOUBLE_EQ(Find(r, "feasible_forces").worst, 1.7);
  EXPECT_EQ(Find(r, "completed").verdict, Verdict::kFail);
  EXPECT_THAT(Find(r, "completed").detail, HasSubstr("integrator failed"));
}

TEST(InvariantMonitor, EnergyInvariantsDoNotApplyToAp) {
  InvariantMonitor m(Method::kAp, SafetyParams{});
  m.Observe(Row(0.0, 20000, 0.1, 1e4));
  m.Observe(Row(0.1, 30000, 0.2, 1e4));
  const auto r = m.Finish(Completed());
  EXPECT_EQ(Find(r, "energy_bound").verdict, Verdict::kNotApplicable);
  EXPECT_EQ(Find(r, "dissipation").verdict, Verdict::kNotApplicable);
  EXPECT_EQ(Find(r, "limiting").verdict, Verdict::kNotApplicable);
  EXPECT_EQ(Find(r, "no_collision").verdict, Verdict::kPass);
}

TEST(InvariantMonitor, NonFiniteValuesAreFailuresNotPasses) {
  InvariantMonitor m(Method::kApPlus, SafetyParams{});
  m.Observe(Row(0.0, 7000, 0.3));
  m.Observe(Row(0.1, NAN, NAN));
  m.Observe(Row(0.2, 7100, 0.3));  // no step from the NaN tick is judged
  const auto r = m.Finish(Completed());
  EXPECT_EQ(Find(r, "energy_bound").verdict, Verdict::kFail);
  EXPECT_DOUBLE_EQ(Find(r, "energy_bound").time, 0.1);
  EXPECT_EQ(Find(r, "no_collision").verdict, Verdict::kFail);
  EXPECT_THAT(Find(r, "no_collision").detail, HasSubstr("not a number on 1 ticks"));
  EXPECT_EQ(Find(r, "dissipation").ticks_checked, 0);
  // No pair at all (d* = +inf) is a valid distance.
  InvariantMonitor free(Method::kApPlus, SafetyParams{});
  free.Observe(Row(0.0, 0, INFINITY));
  EXPECT_EQ(Find(free.Finish(Completed()), "no_collision").verdict, Verdict::kPass);
  // No tick: nothing is certified.
  InvariantMonitor none(Method::kApPlus, SafetyParams{});
  const auto n = none.Finish(SimulationResult{});
  EXPECT_EQ(Find(n, "energy_bound").verdict, Verdict::kNotApplicable);
  EXPECT_EQ(Find(n, "no_collision").verdict, Verdict::kNotApplicable);
}

// Eq. (13) drops f_o only for E_A > E_A,max; eq. (19) gives lambda_E = 0
// already at E_A = E_A,max.
TEST(InvariantMonitor, LimitingThresholdFollowsTheLaw) {
  for (Method method : {Method::kApPlus, Method::kApPlusSwitch}) {
    InvariantMonitor m(method, SafetyParams{});
    m.Observe(Row(0.0, 6800, 0.5, 3.0));  // exactly E_A,max, f_o^L = 3
    const auto r = m.Finish(Completed());
    // AP+ limits from E_A >= E_A,max (eq. 19: lambda_E = 0 there); the
    // switching law (eq. 13) only above it: no tick to judge.
    EXPECT_EQ(Find(r, "limiting").verdict,
              method == Method::kApPlus ? Verdict::kFail : Verdict::kNotExercised)
        << ToString(method);
  }
}

// A run that never exceeds E_A,max shows nothing about dissipation and
// limiting: "not exercised", never "pass"; the verdict lists them as not
// shown, and a baseline method (AP) is never certified.
TEST(InvariantMonitor, RulesWithoutATickAreNotExercised) {
  InvariantMonitor m(Method::kApPlus, SafetyParams{});
  m.Observe(Row(0.000, 100, 0.5));
  m.Observe(Row(0.001, 200, 0.4, 50.0));  // f_o^L > 0 below E_A,max: allowed
  const auto r = m.Finish(Completed());
  EXPECT_EQ(Find(r, "dissipation").verdict, Verdict::kNotExercised);
  EXPECT_EQ(Find(r, "dissipation").ticks_checked, 0);
  EXPECT_EQ(Find(r, "limiting").verdict, Verdict::kNotExercised);
  EXPECT_STREQ(ToString(Verdict::kNotExercised), "not exercised");
  Evidence e;
  e.method = Method::kApPlus;
  test::GivePassingPrecondition(&e);
  e.floor.falsification_simulations = 0;  // a floor of nothing: only the invariants speak
  e.floor.suite_time = 0;
  RunEvidence run;
  run.counts = true;
  run.invariants = r;
  e.runs = {run};
  DecideVerdict(&e);
  EXPECT_TRUE(e.pass);
  ASSERT_EQ(e.not_shown.size(), 2u);
  EXPECT_THAT(e.not_shown[0], HasSubstr("dissipation: not exercised"));
  EXPECT_THAT(e.not_shown[1], HasSubstr("limiting: not exercised"));
  // One run that exercised them is enough.
  InvariantMonitor hot(Method::kApPlus, SafetyParams{});
  hot.Observe(Row(0.000, 7000, 0.5));
  hot.Observe(Row(0.001, 6900, 0.5));
  run.invariants = hot.Finish(Completed());
  e.runs.push_back(run);
  DecideVerdict(&e);
  EXPECT_TRUE(e.not_shown.empty());
  e.method = Method::kAp;
  DecideVerdict(&e);
  EXPECT_FALSE(e.pass);
  ASSERT_FALSE(e.reasons.empty());
  EXPECT_THAT(e.reasons[0], HasSubstr("method ap is a baseline"));
}

Scenario Load(const std::string& file) { return LoadScenario(kScenarios + "/" + file); }

// On the M545: the overspeed scenario starts at E_A = 7746 J > E_A,max with a
// zero nominal command; AP+ must dissipate with f_o^L = 0 on every tick above
// E_A,max.
TEST(InvariantMonitor, OverspeedStartOnTheM545HoldsEveryInvariant) {
  const Scenario s = Load("m545_overspeed.yaml");
  InvariantMonitor m(s.method, s.params);
  SimulationOptions so;
  so.record_trace = false;
  so.on_tick = [&](const TraceRow& row) { m.Observe(row); };
  const SimulationResult res = Simulate(s, so);
  const auto r = m.Finish(res);
  for (const auto& i : r) EXPECT_EQ(i.verdict, Verdict::kPass) << i.id << ": " << i.detail;
  EXPECT_GT(Find(r, "dissipation").ticks_checked, 10);  // 17 ticks (17 ms) above E_A,max
  EXPECT_GT(Find(r, "limiting").ticks_checked, 10);
  EXPECT_GT(res.max_energy, s.params.ap_plus.E_A_max);
}

// The limiting check on the command sent: above E_A,max, AP+ sends exactly
// what it sends with no nominal command (f_o := g); with limiting ablated the
// nominal command (here f_o = 0, so f_o - g = -g) leaks into the command and
// the limiting invariant fails on what was sent.
TEST(InvariantMonitor, LimitingIsCheckedOnTheCommandSent) {
  for (bool ablated : {false, true}) {
    Scenario s = Load("m545_overspeed.yaml");
    s.duration = 0.05;
    s.params.ap_plus.enable_limiting = !ablated;
    InvariantMonitor m(s.method, s.params);
    long probed = 0;
    double worst = 0;
    SimulationOptions so;
    so.record_trace = false;
    so.probe_nominal = true;
    so.on_tick = [&](const TraceRow& row) {
      m.Observe(row);
      if (std::isnan(row.nominal_influence)) return;
      ++probed;
      worst = std::max(worst, row.nominal_influence);
      EXPECT_GE(row.diag.E_A, s.params.ap_plus.E_A_max);  // probed only where the law cuts
    };
    const auto r = m.Finish(Simulate(s, so));
    EXPECT_GT(probed, 5) << ablated;
    if (ablated) {
      EXPECT_GT(worst, 1.0) << "|g| of the M545 is kN m";
      EXPECT_EQ(Find(r, "limiting").verdict, Verdict::kFail);
    } else {
      EXPECT_EQ(worst, 0.0);
      EXPECT_EQ(Find(r, "limiting").verdict, Verdict::kPass);
    }
  }
}

// The same start with E_A,max above V_c_hat and no damping: the energy that
// the overspeed brings is no longer dissipated before contact.
TEST(InvariantMonitor, OverspeedWithoutRegulationBreaksTheBound) {
  Scenario s = Load("m545_overspeed.yaml");
  s.params.ap_plus.E_A_trans = 9000;
  s.params.ap_plus.E_A_max = 12000;
  InvariantMonitor m(s.method, s.params);
  SimulationOptions so;
  so.record_trace = false;
  so.on_tick = [&](const TraceRow& row) { m.Observe(row); };
  const auto r = m.Finish(Simulate(s, so));
  EXPECT_EQ(Find(r, "energy_bound").verdict, Verdict::kFail) << Find(r, "energy_bound").detail;
}

TEST(CertifyDistance, ExactAndFastTiersAgreeAtAStartPosture) {
  const Scenario s = Load("m545_overspeed.yaml");
  const model::RobotModel& model = *s.model;
  const ExactDistanceCheck c = CertifyDistance(model, s.q0);
  ASSERT_TRUE(c.evaluated);
  EXPECT_EQ(c.verdict, Verdict::kPass) << c.detail;
  EXPECT_NEAR(c.exact, 0.9175776824, 1e-9);  // d* of the trace's first row
  EXPECT_LE(std::abs(c.exact - c.fast), 1e-9);
  EXPECT_FALSE(CertifyDistance(model, Eigen::VectorXd()).evaluated);
}

TEST(CertifyConfig, DefaultConfigAppliesItsMethodToEveryScenario) {
  const CertifyConfig c = LoadCertifyConfig(kScenarios + "/certify/m545_ap_plus.yaml");
  EXPECT_EQ(c.name, "m545_ap_plus");
  EXPECT_EQ(c.method, Method::kApPlus);
  EXPECT_TRUE(c.warnings.empty());
  ASSERT_EQ(c.scenarios.size(), 4u);
  for (const Scenario& s : c.scenarios) {
    EXPECT_EQ(s.method, Method::kApPlus);
    EXPECT_DOUBLE_EQ(s.params.ap_plus.E_A_max, 6800);
  }
  ASSERT_EQ(c.falsification.scenarios.size(), 1u);
  EXPECT_EQ(c.falsification.optimizers,
            (std::vector<Optimizer>{Optimizer::kNelderMead, Optimizer::kRandom}));
  const FalsifierOptions& f = c.falsification.search;
  EXPECT_TRUE(f.space.search_start);
  EXPECT_EQ(f.init_samples, 1);
  EXPECT_EQ(f.restart_after, 10);
  EXPECT_EQ(f.coarse_restarts, 2);
  EXPECT_DOUBLE_EQ(f.initial_step, 1.0);
  EXPECT_DOUBLE_EQ(f.box_margin, 0.5);
  EXPECT_DOUBLE_EQ(f.saturation_weight, 0.05);
  EXPECT_EQ(c.rate_sweep.rates.front(), 50);
  EXPECT_GE(c.inputs.size(), 6u);  // config, robot, 4 + 1 scenarios
  EXPECT_EQ(model::HashFiles(c.inputs).size(), 16u);
  EXPECT_NE(model::HashFiles(c.inputs), model::HashFiles({c.inputs.front()}));
}

TEST(CertifyConfig, MutantConfigKeepsItsUnsafeParametersWithAWarning) {
  const CertifyConfig c =
      LoadCertifyConfig(kScenarios + "/certify/m545_mutant_energy_ceiling.yaml");
  ASSERT_EQ(c.warnings.size(), 1u);
  EXPECT_THAT(c.warnings[0].text, HasSubstr("E_A_max = 9000"));
  EXPECT_DOUBLE_EQ(c.falsification.scenarios[0].params.ap_plus.E_A_max, 9000);
}

TEST(CertifyConfig, AScenarioOfAnotherRobotIsRejected) {
  const fs::path dir = fs::temp_directory_path() / "apverify_certify_config_test";
  fs::create_directories(dir);
  // A copy of the M545 description under another name is another robot file.
  fs::copy_file(model::BuiltinRobotPath(), dir / "other.yaml",
                fs::copy_options::overwrite_existing);
  std::ifstream in(kScenarios + "/m545_overspeed.yaml");
  std::stringstream text;
  text << in.rdbuf();
  std::string sc = text.str();
  sc.replace(sc.find("robot: builtin"), 14, "robot: other.yaml");
  std::ofstream(dir / "scenario.yaml") << sc;
  std::ofstream(dir / "config.yaml") << "name: x\nmethod: {name: ap+}\nscenarios: [scenario.yaml]\n"
                                        "falsification: {scenarios: [scenario.yaml]}\nseed: -3\n";
  try {
    LoadCertifyConfig((dir / "config.yaml").string());
    FAIL() << "accepted";
  } catch (const model::InputError& e) {
    const std::string all = e.what();
    EXPECT_THAT(all, HasSubstr("config.yaml:3:"));
    EXPECT_THAT(all, HasSubstr("every scenario must run the config's robot"));
    EXPECT_THAT(all, HasSubstr("seed = -3; must be an integer in [0, 2^64)"));
  }
  fs::remove_all(dir);
}

// The falsification's search settings are validated like every key: a start
// search under AP, a step outside [0, 1] and a negative count are named.
TEST(CertifyConfig, SearchSettingsAreValidated) {
  const fs::path dir = fs::temp_directory_path() / "apverify_certify_search_test";
  fs::create_directories(dir);
  fs::copy_file(kScenarios + "/m545_overspeed.yaml", dir / "scenario.yaml",
                fs::copy_options::overwrite_existing);
  std::ofstream(dir / "config.yaml")
      << "name: x\nmethod: {name: ap}\nscenarios: [scenario.yaml]\n"
         "falsification:\n  scenarios: [scenario.yaml]\n  search_start: true\n"
         "  initial_step: 1.5\n  coarse_restarts: -1\n";
  try {
    LoadCertifyConfig((dir / "config.yaml").string());
    FAIL() << "accepted";
  } catch (const model::InputError& e) {
    const std::string all = e.what();
    EXPECT_THAT(all, HasSubstr("config.yaml:6:"));
    EXPECT_THAT(all, HasSubstr("falsification.search_start"));
    EXPECT_THAT(all, HasSubstr("needs method ap+ or ap+switch"));
    EXPECT_THAT(all, HasSubstr("falsification.initial_step = 1.5"));
    EXPECT_THAT(all, HasSubstr("must be in [0, 1]"));
    EXPECT_THAT(all, HasSubstr("falsification.coarse_restarts"));
  }
  fs::remove_all(dir);
}

// The continuous-time bound's block is read and validated like every key:
// good values reach every run's tolerances; a negative or fractional budget,
// a margin below 1 and an unknown key are named at their line.
TEST(CertifyConfig, DistanceBoundBlockIsReadAndValidated) {
  const fs::path dir = fs::temp_directory_path() / "apverify_certify_bound_test";
  fs::create_directories(dir);
  fs::copy_file(kScenarios + "/m545_overspeed.yaml", dir / "scenario.yaml",
                fs::copy_options::overwrite_existing);
  std::ofstream(dir / "good.yaml")
      << "name: x\nmethod: {name: ap+}\nscenarios: [scenario.yaml]\n"
         "falsification: {scenarios: [scenario.yaml]}\n"
         "distance_bound: {refine_budget: 500, acceleration_margin: 3}\n";
  const CertifyConfig c = LoadCertifyConfig((dir / "good.yaml").string());
  EXPECT_EQ(c.tolerances.distance_bound.refine_budget, 500);
  EXPECT_EQ(c.tolerances.distance_bound.acceleration_margin, 3.0);
  const CertifyConfig d = LoadCertifyConfig(kScenarios + "/certify/m545_ap_plus.yaml");
  EXPECT_EQ(d.tolerances.distance_bound.refine_budget, DistanceBoundOptions{}.refine_budget);
  for (const char* bad : {"refine_budget: -1", "refine_budget: 2.5", "acceleration_margin: 0.5",
                          "acceleration_margin: .nan", "acceleration_margin: 1e9",
                          "refine_budgt: 10"}) {
    std::ofstream(dir / "config.yaml") << "name: x\nmethod: {name: ap+}\n"
                                          "scenarios: [scenario.yaml]\n"
                                          "falsification: {scenarios: [scenario.yaml]}\n"
                                          "distance_bound:\n  "
                                       << bad << "\n";
    try {
      LoadCertifyConfig((dir / "config.yaml").string());
      ADD_FAILURE() << "accepted " << bad;
    } catch (const model::InputError& e) {
      const std::string all = e.what();
      const std::string key = std::string(bad).substr(0, std::string(bad).find(':'));
      EXPECT_THAT(all, HasSubstr("config.yaml:6:")) << bad;
      EXPECT_THAT(all, HasSubstr("distance_bound." + key)) << bad;
    }
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace apverify::analysis
