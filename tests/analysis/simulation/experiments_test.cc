// The three comparison experiments (AP against AP+, Table 1 parameters) on
// the shipped scenarios analysis/scenarios/exp*_*.yaml, at their full
// durations: each experiment is simulated once per test program (about 1-2 s
// per experiment) and shared by its tests.
#include "analysis/simulation/experiments.h"

#include <cmath>
#include <map>
#include <memory>

#include <gtest/gtest.h>

#ifndef APVERIFY_SCENARIO_DIR
#error "APVERIFY_SCENARIO_DIR must name the shipped scenario folder"
#endif

namespace apverify::analysis {
namespace {

const ExperimentResult& Result(int number) {
  static std::map<int, std::unique_ptr<ExperimentResult>> cache;
  auto& slot = cache[number];
  if (!slot)
    slot = std::make_unique<ExperimentResult>(
        RunExperiment(FindExperiment(number), APVERIFY_SCENARIO_DIR));
  return *slot;
}

void ExpectCompleted(const ExperimentResult& e) {
  EXPECT_TRUE(e.ap.result.completed) << e.ap.result.failure;
  EXPECT_TRUE(e.ap_plus.result.completed) << e.ap_plus.result.failure;
  EXPECT_EQ(e.ap.method, Method::kAp);
  EXPECT_EQ(e.ap_plus.method, Method::kApPlus);
}

// Both methods run with the Table 1 defaults, whatever the file's method block says.
TEST(ExperimentsTest, BothMethodsUseTable1Parameters) {
  const ExperimentResult& e = Result(3);
  const SafetyParams defaults;
  EXPECT_EQ(e.ap.scenario.params.ap.alpha, defaults.ap.alpha);
  EXPECT_EQ(e.ap.scenario.params.ap.kappa, defaults.ap.kappa);
  EXPECT_EQ(e.ap_plus.scenario.params.ap_plus.E_A_max, defaults.ap_plus.E_A_max);
  EXPECT_EQ(e.ap_plus.scenario.params.ap_plus.f_max, defaults.ap_plus.f_max);
  EXPECT_EQ(e.ap.scenario.duration, e.ap_plus.scenario.duration);
}

// Experiment 1: AP drives the shovel into the wheel (d* reaches 0).
TEST(ExperimentsTest, Exp1ApCollides) {
  const ExperimentResult& e = Result(1);
  ExpectCompleted(e);
  EXPECT_TRUE(e.ap.metrics.collided);
  EXPECT_LE(e.ap.metrics.min_distance, 0.0);
  EXPECT_TRUE(std::isfinite(e.ap.metrics.first_contact_time));
}

// Experiment 1: AP+ keeps d* > 0 and pulls the shovel back before AP even touches the wheel.
TEST(ExperimentsTest, Exp1ApPlusAvoidsAndPullsBack) {
  const ExperimentResult& e = Result(1);
  const ExperimentMetrics& m = e.ap_plus.metrics;
  EXPECT_FALSE(m.collided);
  EXPECT_GT(m.min_distance, 0.1);  // d_end = 0.144 m; E_A < V_c_hat keeps d* > 0.8 - 0.68
  EXPECT_LT(m.max_energy, e.ap_plus.result.energy_bound);
  ASSERT_TRUE(std::isfinite(m.pull_back_time));
  EXPECT_LT(m.pull_back_time, e.ap.metrics.first_contact_time);
  // The operator keeps pushing: the reference stays far inside the wheel.
  EXPECT_GT(m.final_tracking_error, 1.0);
  EXPECT_FALSE(m.saturated);
}

// Experiment 2: AP+ brings the shovel into the passage, to within the stated tolerance of the reference.
TEST(ExperimentsTest, Exp2ApPlusEntersPassage) {
  const ExperimentResult& e = Result(2);
  ExpectCompleted(e);
  const ExperimentMetrics& m = e.ap_plus.metrics;
  EXPECT_FALSE(m.collided);
  EXPECT_TRUE(m.final_in_passage);
  EXPECT_LE(m.final_tracking_error, e.spec.passage_tolerance);
  EXPECT_NEAR(m.final_x_s, m.final_x_s_ref, e.spec.passage_tolerance);
}

// Experiment 2: AP's repulsions from the legs and the chassis stall the shovel outside the passage.
TEST(ExperimentsTest, Exp2ApStallsOutsidePassage) {
  const ExperimentResult& e = Result(2);
  const ExperimentMetrics& m = e.ap.metrics;
  EXPECT_FALSE(m.collided);
  EXPECT_FALSE(m.entered_passage);
  EXPECT_FALSE(m.final_in_passage);
  EXPECT_GT(m.final_tracking_error, 0.2);
  EXPECT_GT(m.final_x_s - m.final_x_s_ref, 0.2);  // short of the reference's depth
}

// Experiment 3: both methods avoid the scratch and resume tracking afterwards.
TEST(ExperimentsTest, Exp3BothAvoidAndResume) {
  const ExperimentResult& e = Result(3);
  ExpectCompleted(e);
  for (const ExperimentRun* run : {&e.ap, &e.ap_plus}) {
    SCOPED_TRACE(ToString(run->method));
    EXPECT_FALSE(run->metrics.collided);
    EXPECT_GT(run->metrics.min_distance, 0.1);
    EXPECT_TRUE(run->metrics.resumed_tracking) << run->metrics.final_tracking_error;
  }
}

// Experiment 3: AP's avoiding motion (peak x_S deflection) is larger than AP+'s.
TEST(ExperimentsTest, Exp3ApDeflectsMoreThanApPlus) {
  const ExperimentResult& e = Result(3);
  EXPECT_GT(e.ap_plus.metrics.peak_deflection, 0.05);  // AP+ does have to avoid
  EXPECT_GT(e.ap.metrics.peak_deflection, 1.5 * e.ap_plus.metrics.peak_deflection);
}

// x_S of the tracked point equals its cabin-frame x coordinate at the current cabin angle.
TEST(ExperimentsTest, ShovelExtensionIsCabinFrameX) {
  const ExperimentResult& e = Result(3);
  const auto& trace = e.ap_plus.result.trace;
  ASSERT_EQ(trace.size(), e.ap_plus.x_s.size());
  for (size_t k = 0; k < trace.size(); k += 50) {
    const double c = std::cos(trace[k].q[0]), s = std::sin(trace[k].q[0]);
    const Eigen::Vector3d& p = trace[k].p_tracked;
    EXPECT_NEAR(e.ap_plus.x_s[k], c * p.x() + s * p.y(), 1e-6) << "t = " << trace[k].t;
  }
}

// ShovelExtension removes the boom plane's offset and clamps points inside it.
TEST(ExperimentsTest, ShovelExtensionFormula) {
  EXPECT_NEAR(ShovelExtension({3.0, 4.0, 1.0}, {0, 0}, 0.0), 5.0, 1e-12);
  EXPECT_NEAR(ShovelExtension({4.0, -0.28, 0}, {0, 0}, 0.28), 4.0, 1e-12);
  EXPECT_EQ(ShovelExtension({0.1, 0, 0}, {0, 0}, 0.28), 0.0);
}

// Unknown experiment numbers are rejected with the rule.
TEST(ExperimentsTest, FindExperimentRejectsUnknown) {
  EXPECT_EQ(FindExperiment(2).key, "exp2");
  EXPECT_THROW(FindExperiment(4), std::invalid_argument);
}

// The Markdown table has a header and one row per run.
TEST(ExperimentsTest, TableHasOneRowPerRun) {
  const std::string t = ExperimentTableMarkdown({Result(3)});
  EXPECT_NE(t.find("| peak deflection [m] |"), std::string::npos);
  EXPECT_NE(t.find("| ap |"), std::string::npos);
  EXPECT_NE(t.find("| ap+ |"), std::string::npos);
}

}  // namespace
}  // namespace apverify::analysis
