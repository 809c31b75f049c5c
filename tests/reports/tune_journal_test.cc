// The tuning journal's stages are exact: a falsifier's full result (its
// best input and start state included) and a trade-off point (the fit's
// Jacobian included) come back bit for bit through the journal's text; a
// bad field names the key; the header's comparison names the option.
#include "reports/tune_journal.h"

#include <cmath>
#include <cstring>
#include <limits>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "model/yaml_reader.h"

namespace apverify::reports {
namespace {

using ::testing::HasSubstr;
using nlohmann::json;

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

analysis::FalsifierResult SomeResult() {
  analysis::FalsifierResult r;
  r.falsified = true;
  r.simulations = 41;
  r.best_index = 17;
  r.first_violation_simulations = 18;
  r.violations = 2;
  r.classification = analysis::Violation::kAssumption;
  r.numerical_failures = 1;
  r.invalid_runs = 3;
  r.saturated_runs = 4;
  r.rejected_starts = 5;
  r.uniform_samples = 6;
  r.uniform_violations = 7;
  r.uniform_incomplete = 8;
  r.violation_probability_upper = NAN;
  r.restart_seeds = {std::numeric_limits<uint64_t>::max(), 0, 12345};
  analysis::Evaluation& e = r.best;
  e.x = Eigen::VectorXd::LinSpaced(5, -1.0 / 3.0, 2.0 / 7.0);
  e.completed = true;
  e.saturated = true;
  e.max_saturation_ratio = 1.0 + 1e-15;
  e.q0 = Eigen::VectorXd::Constant(3, 0.1 + 0.2);
  e.qdot0 = Eigen::VectorXd(0);
  e.failure = "none";
  e.classification = analysis::Violation::kGuarantee;
  e.left_joint_range = true;
  e.max_range_excursion = 5e-324;
  e.start_in_safe_set = false;
  e.first_saturation_time = INFINITY;
  analysis::Robustness& o = e.robustness;
  o.rho = -1.0 / 9.0;
  o.energy_margin = -INFINITY;
  o.distance_margin = 0.123456789012345678;
  o.min_distance = -0.0;
  o.min_distance_ticks = 1e300;
  o.time_of_min = 2.4990000000000001;
  o.q_at_min_distance = Eigen::VectorXd::Constant(2, 1.0 / 3.0);
  o.max_energy = 8123.456;
  o.energy_bound = 8000;
  o.refinements = 9;
  o.broken = analysis::Margin::kDistance;
  o.violation_time = 0.5;
  o.non_finite_ticks = 10;
  return r;
}

void ExpectSameResult(const analysis::FalsifierResult& a, const analysis::FalsifierResult& b) {
  EXPECT_EQ(b.falsified, a.falsified);
  EXPECT_EQ(b.simulations, a.simulations);
  EXPECT_EQ(b.best_index, a.best_index);
  EXPECT_EQ(b.first_violation_simulations, a.first_violation_simulations);
  EXPECT_EQ(b.violations, a.violations);
  EXPECT_EQ(b.classification, a.classification);
  EXPECT_EQ(b.numerical_failures, a.numerical_failures);
  EXPECT_EQ(b.invalid_runs, a.invalid_runs);
  EXPECT_EQ(b.saturated_runs, a.saturated_runs);
  EXPECT_EQ(b.rejected_starts, a.rejected_starts);
  EXPECT_EQ(b.uniform_samples, a.uniform_samples);
  EXPECT_EQ(b.uniform_violations, a.uniform_violations);
  EXPECT_EQ(b.uniform_incomplete, a.uniform_incomplete);
  EXPECT_EQ(std::isnan(b.violation_probability_upper), std::isnan(a.violation_probability_upper));
  EXPECT_EQ(b.restart_seeds, a.restart_seeds);
  const analysis::Evaluation &x = a.best, &y = b.best;
  ASSERT_EQ(y.x.size(), x.x.size());
  for (Eigen::Index i = 0; i < x.x.size(); ++i) EXPECT_TRUE(SameBits(y.x[i], x.x[i]));
  ASSERT_EQ(y.q0.size(), x.q0.size());
  for (Eigen::Index i = 0; i < x.q0.size(); ++i) EXPECT_TRUE(SameBits(y.q0[i], x.q0[i]));
  EXPECT_EQ(y.qdot0.size(), x.qdot0.size());
  EXPECT_EQ(y.completed, x.completed);
  EXPECT_EQ(y.saturated, x.saturated);
  EXPECT_TRUE(SameBits(y.max_saturation_ratio, x.max_saturation_ratio));
  EXPECT_EQ(y.failure, x.failure);
  EXPECT_EQ(y.classification, x.classification);
  EXPECT_EQ(y.left_joint_range, x.left_joint_range);
  EXPECT_TRUE(SameBits(y.max_range_excursion, x.max_range_excursion));
  EXPECT_EQ(y.start_in_safe_set, x.start_in_safe_set);
  EXPECT_TRUE(SameBits(y.first_saturation_time, x.first_saturation_time));
  const analysis::Robustness &o = x.robustness, &p = y.robustness;
  for (auto [u, v] : {std::pair{o.rho, p.rho}, {o.energy_margin, p.energy_margin},
                      {o.distance_margin, p.distance_margin}, {o.min_distance, p.min_distance},
                      {o.min_distance_ticks, p.min_distance_ticks}, {o.time_of_min, p.time_of_min},
                      {o.max_energy, p.max_energy}, {o.energy_bound, p.energy_bound},
                      {o.violation_time, p.violation_time}})
    EXPECT_TRUE(SameBits(u, v)) << u << " " << v;
  ASSERT_EQ(p.q_at_min_distance.size(), o.q_at_min_distance.size());
  EXPECT_TRUE(SameBits(p.q_at_min_distance[1], o.q_at_min_distance[1]));
  EXPECT_EQ(p.refinements, o.refinements);
  EXPECT_EQ(p.broken, o.broken);
  EXPECT_EQ(p.non_finite_ticks, o.non_finite_ticks);
}

TEST(TuneJournal, FalsifierResultRoundTripsExactly) {
  const analysis::FalsifierResult a = SomeResult();
  const analysis::FalsifierResult b =
      FalsifierResultFromJson(json::parse(FalsifierResultToJson(a).dump()), "here");
  ExpectSameResult(a, b);
}

TEST(TuneJournal, TradeoffPointRoundTripsExactly) {
  analysis::TradeoffPoint p;
  p.margin = {500, analysis::MarginSource::kChosen};
  p.fit.initial.E_A_max = 6800.000000000001;
  p.fit.fitted.d_end = 0.1 + 0.2;
  p.fit.fitted.enable_limiting = false;
  p.fit.final_cost = 1.0 / 3.0;
  p.fit.start_fractions = {0.25, 1.0 / 7.0};
  p.fit.usable = true;
  p.fit.iterations = 12;
  p.fit.evaluations = 345;
  p.fit.termination = "CONVERGENCE";
  p.fit.full_report = "line 1\nline \"2\"";
  p.fit.jacobian = Eigen::MatrixXd(3, 2);
  p.fit.jacobian << 1, 2, 3, 4, 5, 1.0 / 3.0;
  p.fit.residuals = Eigen::VectorXd::Constant(3, -0.5);
  p.fit.fraction_scale = {4800, 0.13};
  p.metrics.hard[1] = 0.9042;
  p.metrics.smooth[4] = NAN;
  p.metrics.simulations = 33;
  p.falsification = SomeResult();
  p.rates = {{10, true, false, -0.25, 3, 1, 2, 15}, {1000, false, true, 0.0654, 15, 2, 2, 15}};
  p.slowest_unfalsified_rate = 1000;
  p.fastest_violated_rate = 10;
  p.wall_s = 2.5;
  const analysis::TradeoffPoint q =
      TradeoffPointFromJson(json::parse(TradeoffPointToJson(p).dump()), "here");
  EXPECT_EQ(q.margin.margin, 500);
  EXPECT_TRUE(q.chosen());
  EXPECT_TRUE(SameBits(q.fit.initial.E_A_max, 6800.000000000001));
  EXPECT_TRUE(SameBits(q.fit.fitted.d_end, 0.1 + 0.2));
  EXPECT_FALSE(q.fit.fitted.enable_limiting);
  EXPECT_TRUE(SameBits(q.fit.final_cost, 1.0 / 3.0));
  EXPECT_EQ(q.fit.start_fractions, p.fit.start_fractions);
  EXPECT_TRUE(q.fit.usable);
  EXPECT_EQ(q.fit.iterations, 12);
  EXPECT_EQ(q.fit.evaluations, 345);
  EXPECT_EQ(q.fit.termination, "CONVERGENCE");
  EXPECT_EQ(q.fit.full_report, p.fit.full_report);
  ASSERT_EQ(q.fit.jacobian.rows(), 3);
  ASSERT_EQ(q.fit.jacobian.cols(), 2);
  EXPECT_TRUE(SameBits(q.fit.jacobian(2, 1), 1.0 / 3.0));
  EXPECT_EQ(q.fit.jacobian(1, 0), 3);
  EXPECT_EQ(q.fit.residuals.size(), 3);
  EXPECT_EQ(q.fit.fraction_scale, p.fit.fraction_scale);
  EXPECT_EQ(q.metrics.hard[1], 0.9042);
  EXPECT_TRUE(std::isnan(q.metrics.smooth[4]));
  EXPECT_EQ(q.metrics.simulations, 33);
  ExpectSameResult(p.falsification, q.falsification);
  ASSERT_EQ(q.rates.size(), 2u);
  EXPECT_TRUE(q.rates[0].falsified);
  EXPECT_EQ(q.rates[1].simulations, 15);
  EXPECT_TRUE(q.rates[1].unresolved);
  EXPECT_EQ(q.rates[0].runs, 1);
  EXPECT_EQ(q.rates[1].runs_planned, 2);
  EXPECT_EQ(q.rates[1].budget, 15);
  EXPECT_EQ(q.slowest_unfalsified_rate, 1000);
  EXPECT_EQ(q.fastest_violated_rate, 10);
  EXPECT_EQ(TradeoffPointToJson(q).dump(), TradeoffPointToJson(p).dump());
}

TEST(TuneJournal, BadFieldsAreNamed) {
  json j = FalsifierResultToJson(SomeResult());
  j["best"]["x"][2] = "x";
  j["best"]["robustness"]["broken"] = "both";
  j["restart_seeds"][0] = -1;
  try {
    FalsifierResultFromJson(j, "out/tune_journal.jsonl:3");
    FAIL() << "accepted";
  } catch (const model::InputError& e) {
    std::string all;
    for (const auto& m : e.messages()) all += m + "\n";
    EXPECT_THAT(all, HasSubstr("out/tune_journal.jsonl:3: key falsification.best.x[2] = \"x\""));
    EXPECT_THAT(all, HasSubstr("key falsification.best.robustness.broken = \"both\""));
    EXPECT_THAT(all, HasSubstr("key falsification.restart_seeds[0] = -1"));
  }
  json h = {{"journal", "apverify tune"}, {"format", 1}, {"seed", 1},
            {"options", {{"plots", true}, {"certify", true}, {"certify_config", "a.yaml"}}}};
  json now = h;
  now["options"]["certify_config"] = "b.yaml";
  const auto diff = TuneJournalMismatches(h, now);
  ASSERT_EQ(diff.size(), 1u);
  EXPECT_EQ(diff[0], "option --certify-config: the journal's a.yaml, now b.yaml");
}

}  // namespace
}  // namespace apverify::reports
