// The certificate's universal claims gated as they must be (issue 33): each
// defect class the audit found, reproduced with the tests' own data, now
// fails the verdict or refuses the config.
//  - a suite mixing control rates: the precondition is judged at every rate a
//    deciding run uses, whatever the order of the scenarios;
//  - a precondition that could not be computed fails the verdict; a joint
//    whose lower limit equals its upper is enclosed (a box of width 0) and
//    gated like any other;
//  - a loose integrator accuracy, or one without error control, is refused;
//  - the precondition does not depend on the seed (no sample decides it);
//  - a breach of assumption A3 where the distance bound used it leaves the
//    bound inconclusive.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "analysis/certification/certify_config.h"
#include "analysis/certification/distance_bound.h"
#include "analysis/certification/engine.h"
#include "analysis/certification/evidence.h"
#include "analysis/simulation/scenario.h"
#include "analysis/simulation/simulator.h"
#include "model/yaml_reader.h"
#include "tests/support/evidence_fixture.h"

namespace apverify::analysis {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

const std::string kScenarios = APVERIFY_SCENARIO_DIR;

std::string Slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class ProofGatesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("apverify_proof_gates_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // The shipped torque schedule, 0.3 s, at `rate` [Hz] with `extra` lines.
  std::string Scenario(const std::string& name, double rate, const std::string& extra = "") {
    std::string text = Slurp(kScenarios + "/m545_torque_schedule.yaml");
    const std::string from = "control_rate: 1000";
    text.replace(text.find(from), from.size(), "control_rate: " + std::to_string(rate));
    const std::string old_name = "name: m545_torque_schedule";
    text.replace(text.find(old_name), old_name.size(), "name: " + name);
    const fs::path p = dir_ / (name + ".yaml");
    std::ofstream(p) << text << extra;
    return p.string();
  }
  // A config of the given suite, no experiments nor falsification beyond a
  // smoke test's.
  std::string Config(const std::vector<std::string>& suite, uint64_t seed = 1,
                     const std::string& extra = "") {
    std::ostringstream c;
    c << "name: gates\nseed: " << seed << "\nrobot: builtin\nmethod: {name: ap+}\nscenarios: [";
    for (size_t i = 0; i < suite.size(); ++i) c << (i ? ", " : "") << suite[i];
    c << "]\nscenario_duration: 0.3\nexperiments: {enabled: false}\nfalsification:\n"
         "  scenarios: [" << suite.front() << "]\n  optimizers: [random]\n  budget: 1\n"
         "  duration: 0.3\nevidence_floor: {falsification_simulations: 1, "
         "falsification_horizon: 0.1, control_points: 1, suite_time: 0.1}\n"
      << extra;
    const fs::path p = dir_ / "config.yaml";
    std::ofstream(p) << c.str();
    return p.string();
  }
  Evidence Certify(const std::string& config) {
    const CertifyConfig c = LoadCertifyConfig(config);
    CertificationOptions o;
    o.rate_sweep = false;
    return RunCertification(c, o);
  }
  fs::path dir_;
};

bool AnyReason(const Evidence& e, const std::string& text) {
  for (const std::string& r : e.reasons)
    if (r.find(text) != std::string::npos) return true;
  return false;
}

// One scenario at 1 kHz, one at 200 Hz: the precondition fails at 200 Hz
// (it passes from 960 Hz) and so does the verdict, in either order.
TEST_F(ProofGatesTest, ASuiteMixingRatesIsJudgedAtEveryRate) {
  const std::string fast = Scenario("fast", 1000), slow = Scenario("slow", 200);
  for (const auto& suite : {std::vector<std::string>{fast, slow}, std::vector<std::string>{slow, fast}}) {
    const Evidence e = Certify(Config(suite));
    EXPECT_FALSE(e.pass);
    ASSERT_EQ(e.sampled_data_rates.size(), 2u);
    EXPECT_EQ(e.sampled_data_rates[0].bound.rate, 200);
    EXPECT_FALSE(e.sampled_data_rates[0].passes);
    EXPECT_EQ(e.sampled_data_rates[1].bound.rate, 1000);
    EXPECT_TRUE(e.sampled_data_rates[1].passes);
    EXPECT_TRUE(AnyReason(e, "sampled-data precondition at 200 Hz (used by scenario slow"))
        << ::testing::PrintToString(e.reasons);
  }
}

// "Not computed" fails the verdict; it is never a pass.
TEST(ProofGates, APreconditionNotComputedFailsTheVerdict) {
  Evidence e;
  e.method = Method::kApPlus;
  e.floor = EvidenceFloor{0, 0, 0, 0};
  e.sampled_data_maxima.why_not = "dof x has no finite range";
  RunEvidence r;
  r.counts = true;
  r.control_rate = 1000;
  r.group = "scenario";
  r.name = "a";
  e.runs = {r};
  DecideVerdict(&e);
  EXPECT_FALSE(e.pass);
  EXPECT_TRUE(AnyReason(e, "sampled-data precondition at 1000 Hz (used by scenario a): not "
                           "computed: dof x has no finite range"))
      << ::testing::PrintToString(e.reasons);
  // The same evidence with the precondition computed (and the rates judged
  // afresh) passes: the failure was the precondition's alone.
  test::GivePassingPrecondition(&e);
  e.sampled_data_rates.clear();
  DecideVerdict(&e);
  EXPECT_TRUE(e.pass) << ::testing::PrintToString(e.reasons);
}

// A joint whose lower limit equals its upper: the enclosure takes it as a box
// of width 0 and the precondition is computed and gated as for any robot.
TEST_F(ProofGatesTest, ADegenerateJointRangeIsEnclosedAndGated) {
  std::string robot = Slurp(kScenarios + "/../../model/data/m545.yaml");
  const std::string from = "    lower: -1.1\n    upper: 1.0086";  // the dipper
  ASSERT_NE(robot.find(from), std::string::npos);
  robot.replace(robot.find(from), from.size(), "    lower: 0.2\n    upper: 0.2");
  const fs::path m = dir_ / "m545_fixed_dipper.yaml";
  std::ofstream(m) << robot;
  std::string scenario = Slurp(Scenario("fixed", 1000));
  const std::string builtin = "robot: builtin", q0 = "q: [0, 0.5, -0.2, 0.3, -0.6]";
  scenario.replace(scenario.find(builtin), builtin.size(), "robot: " + m.string());
  scenario.replace(scenario.find(q0), q0.size(), "q: [0, 0.5, 0.2, 0.3, -0.6]");
  // Table 1, spelled out: a robot file other than the built-in has no defaults.
  const std::string table1 =
      "{name: ap+, d0: 0.8, alpha: 10000, E_A_max: 6800, E_A_trans: 4800, kappa: 2500, "
      "epsilon: 10, d_start: 0.2, d_end: 0.144, a_max: 5, f_max: 50000, gamma: 8}";
  const std::string method = "method:\n  name: ap+";
  ASSERT_NE(scenario.find(method), std::string::npos);
  scenario.replace(scenario.find(method), method.size(), "method: " + table1);
  const fs::path s = dir_ / "fixed.yaml";
  std::ofstream(s) << scenario;
  std::string config = Slurp(Config({s.string()}));
  config.replace(config.find(builtin), builtin.size(), "robot: " + m.string());
  const std::string config_method = "method: {name: ap+}";
  config.replace(config.find(config_method), config_method.size(), "method: " + table1);
  std::ofstream(dir_ / "config.yaml") << config;
  const Evidence e = Certify((dir_ / "config.yaml").string());
  ASSERT_TRUE(e.sampled_data_maxima.computed) << e.sampled_data_maxima.why_not;
  EXPECT_TRUE(e.sampled_data_maxima.verified);
  EXPECT_EQ(e.enclosure.lower[2], e.enclosure.upper[2]);
  ASSERT_EQ(e.sampled_data_rates.size(), 1u);
  // The verdict follows the precondition, whichever way it goes.
  const bool gate = e.sampled_data_rates[0].passes;
  EXPECT_EQ(AnyReason(e, "sampled-data precondition at 1000 Hz"), !gate);
}

// accuracy 0.5 (a tolerance of kJ per period) and eigen-rk4 (no error
// control) are refused, naming the file, the key and the rule.
TEST_F(ProofGatesTest, LooseOrUncontrolledIntegratorsAreRefused) {
  for (const std::string& integrator :
       {std::string("integrator: {type: rk-merson, accuracy: 0.5, max_step: 0.001}"),
        std::string("integrator: {type: eigen-rk4, accuracy: 1.0e-6, max_step: 0.001}")}) {
    const std::string config = Config({Scenario("loose", 1000, integrator + "\n")});
    try {
      LoadCertifyConfig(config);
      ADD_FAILURE() << "accepted " << integrator;
    } catch (const model::InputError& e) {
      const std::string all = ::testing::PrintToString(e.messages());
      EXPECT_THAT(all, HasSubstr("config.yaml:"));
      EXPECT_THAT(all, HasSubstr("scenarios[0]"));
      EXPECT_THAT(all, integrator.find("eigen-rk4") != std::string::npos
                           ? HasSubstr("no error control")
                           : HasSubstr("integrator.accuracy is 0.5; certification needs at most 1e-05"));
    }
  }
}

// The bound at a rate between the old seeded estimates' thresholds (930 to
// 943 Hz) and the verified one (960 Hz): the same figures and the same
// verdict with any seed.
TEST_F(ProofGatesTest, TheThresholdDoesNotDependOnTheSeed) {
  const std::string s = Scenario("near", 950);
  const Evidence a = Certify(Config({s}, 1)), b = Certify(Config({s}, 987654321));
  ASSERT_EQ(a.sampled_data_rates.size(), 1u);
  ASSERT_EQ(b.sampled_data_rates.size(), 1u);
  EXPECT_EQ(a.sampled_data_rates[0].bound.peak, b.sampled_data_rates[0].bound.peak);
  EXPECT_EQ(a.sampled_data_rates[0].bound.min_rate, b.sampled_data_rates[0].bound.min_rate);
  EXPECT_FALSE(a.sampled_data_rates[0].passes);  // 950 Hz < 960 Hz
  EXPECT_FALSE(a.pass);
  EXPECT_FALSE(b.pass);
}

// A3 with kappa = 1 and no verified acceleration bound (every interval rests
// on A3): at 100 Hz under random torques the accelerations inside some
// intervals exceed their ends', the check at the sub-intervals' midpoints
// finds it, and the bound is inconclusive, not positive.
TEST(ProofGates, ABreachOfA3LeavesTheBoundInconclusive) {
  Scenario s = LoadScenario(kScenarios + "/mutants/ap_plus_low_rate.yaml");
  s.control_rate = 100;
  s.duration = 1.0;
  s.integrator.type = IntegratorType::kEigenRkMerson;
  s.controller.type = ControllerSpec::Type::kTorqueSchedule;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  const model::RobotModel& model = *s.model;
  std::vector<double> times;
  std::vector<Eigen::VectorXd> values;
  for (int k = 0; k <= 10; ++k) {
    Eigen::VectorXd f(model.num_dofs());
    for (int j = 0; j < model.num_dofs(); ++j) f[j] = 0.4 * model.dofs()[j].effort * u(rng);
    times.push_back(0.1 * k);
    values.push_back(f);
  }
  s.controller.torque_schedule = Trajectory(times, values, Interpolation::kLinear);
  DistanceBoundOptions o;
  o.acceleration_margin = 1;
  o.refine_budget = 0;
  ContinuousDistanceBound bound(model, o);
  SimulationOptions so;
  so.record_trace = false;
  so.on_tick = [&](const TraceRow& row) { bound.Observe(row); };
  Simulate(s, so);
  const DistanceBoundResult r = bound.Finish();
  std::printf("A3 with kappa = 1: %ld of %ld checks breached in %ld assumed intervals\n",
              r.a3_breaches, r.a3_checks, r.assumed_intervals);
  EXPECT_EQ(r.proven_intervals, 0);
  EXPECT_GT(r.assumed_intervals, 0);
  EXPECT_GT(r.a3_checks, 0);
  ASSERT_GT(r.a3_breaches, 0);
  EXPECT_NE(r.status, DistanceBoundStatus::kPositive);
}

}  // namespace
}  // namespace apverify::analysis
