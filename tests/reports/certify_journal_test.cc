// The certification journal's part is exact: every field of its runs,
// falsification runs and rates comes back, numbers bit for bit (the
// non-finite ones included) through the text the journal and the MPI ranks
// carry; a bad record names the file, the line and the key; the header's
// comparison names what changed.
#include "reports/certify_journal.h"

#include <cmath>
#include <cstring>
#include <limits>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "analysis/certification/distance_bound.h"
#include "model/yaml_reader.h"

namespace apverify::reports {
namespace {

using ::testing::HasSubstr;
using nlohmann::json;

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

analysis::EvidencePart SomePart() {
  analysis::EvidencePart p;
  analysis::RunEvidence r;
  r.group = "falsification";
  r.name = "ap_plus_control worst input (neldermead run 1)";
  r.source = "/x/\"quoted\" path.yaml";
  r.method = analysis::Method::kApPlusSwitch;
  r.counts = false;
  r.duration = 2.5;
  r.control_rate = 1000;
  r.integrator = analysis::IntegratorType::kEigenRkMerson;
  r.min_distance = 0.1 + 0.2;  // not a short decimal
  r.max_energy = 7999.999999999999;
  r.energy_bound = INFINITY;
  r.refined = true;
  r.collided = true;
  r.saturated = true;
  r.completed = false;
  r.failure = "integrator: step size below 1e-12";
  r.wall_time_s = 1.0 / 3.0;
  analysis::InvariantResult i;
  i.id = "dissipation";
  i.rule = "dE_A/dt <= tol while E_A > E_A,max";
  i.verdict = analysis::Verdict::kNotExercised;
  i.worst = NAN;
  i.limit = -INFINITY;
  i.time = 5e-324;  // the smallest subnormal
  i.ticks_checked = 123456789012;
  i.detail = "no tick above E_A,max";
  r.invariants = {i, i};
  r.invariants[1].verdict = analysis::Verdict::kFail;
  r.exact.evaluated = true;
  r.exact.fast = 0.012345678901234567;
  r.exact.exact = 0.012345678901234566;
  r.exact.body_i = 3;
  r.exact.body_j = 11;
  r.exact.verdict = analysis::Verdict::kPass;
  r.exact.detail = "tiers agree to 1e-15 m";
  r.path_d = {0.5, NAN, -0.0, 1e300};
  r.path_E = {0, INFINITY, 12.25};
  r.distance_bound_status = analysis::DistanceBoundStatus::kInconclusive;
  r.distance_bound = -0.0123;
  r.distance_bound_ticks = -0.32;
  r.distance_bound_time = 0.1 + 0.2;
  r.sampled_min_distance = 0.0721;
  r.bound_intervals = 2500;
  r.bound_refined_intervals = 2325;
  r.bound_inconclusive_intervals = 1;
  r.bound_refine_samples = 13277;
  r.bound_refine_budget = 20000;
  r.bound_inconclusive_from = 1.25;
  r.bound_inconclusive_to = 1.26;
  r.bound_reintegration_gap = 1e-17;
  r.bound_violation_time = NAN;
  r.bound_a3_checks = 258870;
  r.bound_a3_breaches = 3;
  p.runs.push_back(r);
  analysis::FalsificationEvidence f;
  f.scenario = "ap_plus_low_rate";
  f.source = "mutants/ap_plus_low_rate.yaml";
  f.optimizer = analysis::Optimizer::kNelderMead;
  f.run = 3;
  f.seed = std::numeric_limits<uint64_t>::max() - 5;  // above int64's range
  f.budget = 300;
  f.duration = 2.5;
  f.falsified = true;
  f.simulations = 17;
  f.best_rho = -1.0 / 7.0;
  f.energy_margin = -0.25;
  f.distance_margin = 0.0375;
  f.min_distance = 0.0123;
  f.classification = analysis::Violation::kGuarantee;
  f.uniform_samples = 4;
  f.uniform_violations = 1;
  f.violation_probability_upper = 0.5271;
  f.numerical_failures = 2;
  f.wall_time_s = 0.75;
  f.counterexample_file = "counterexamples/1_ap_plus_low_rate_neldermead_run3.json";
  f.replay_command = "apverify replay 'out/counterexamples/1_ap_plus_low_rate_neldermead_run3.json'";
  p.falsification.push_back(f);
  analysis::RateEvidence re;
  re.rate = 141;
  re.probe = true;
  re.from_falsification = false;
  re.simulations = 600;
  re.falsified = false;
  re.best_rho = 0.0851;
  re.classification = analysis::Violation::kNone;
  re.uniform_samples = 300;
  re.violation_probability_upper = 0.009936;
  p.rates.push_back(re);
  p.figures = {{"figures/fig3_exp1.png", "Experiment 1"}};
  p.experiments_table = "| a | b |\n|---|---|\n";
  p.skipped = {"experiments: defined on the built-in M545 only"};
  p.log = {"  no violation after 300 simulations", "line two"};
  return p;
}

TEST(CertifyJournal, PartRoundTripsExactly) {
  const analysis::EvidencePart a = SomePart();
  const json j = json::parse(EvidencePartToJson(a).dump());
  const analysis::EvidencePart b = EvidencePartFromJson(j, "here");
  ASSERT_EQ(b.runs.size(), 1u);
  const analysis::RunEvidence &x = a.runs[0], &y = b.runs[0];
  EXPECT_EQ(y.group, x.group);
  EXPECT_EQ(y.name, x.name);
  EXPECT_EQ(y.source, x.source);
  EXPECT_EQ(y.method, analysis::Method::kApPlusSwitch);
  EXPECT_FALSE(y.counts);
  EXPECT_EQ(y.integrator, analysis::IntegratorType::kEigenRkMerson);
  for (auto [u, v] : {std::pair{x.duration, y.duration}, {x.control_rate, y.control_rate},
                      {x.min_distance, y.min_distance}, {x.max_energy, y.max_energy},
                      {x.energy_bound, y.energy_bound}, {x.wall_time_s, y.wall_time_s}})
    EXPECT_TRUE(SameBits(u, v)) << u << " " << v;
  EXPECT_TRUE(y.refined && y.collided && y.saturated && !y.completed);
  EXPECT_EQ(y.failure, x.failure);
  ASSERT_EQ(y.invariants.size(), 2u);
  EXPECT_EQ(y.invariants[0].id, "dissipation");
  EXPECT_EQ(y.invariants[0].rule, x.invariants[0].rule);
  EXPECT_EQ(y.invariants[0].verdict, analysis::Verdict::kNotExercised);
  EXPECT_EQ(y.invariants[1].verdict, analysis::Verdict::kFail);
  EXPECT_TRUE(std::isnan(y.invariants[0].worst));
  EXPECT_TRUE(SameBits(y.invariants[0].limit, -INFINITY));
  EXPECT_TRUE(SameBits(y.invariants[0].time, 5e-324));
  EXPECT_EQ(y.invariants[0].ticks_checked, 123456789012);
  EXPECT_EQ(y.invariants[0].detail, x.invariants[0].detail);
  EXPECT_TRUE(y.exact.evaluated);
  EXPECT_TRUE(SameBits(y.exact.fast, x.exact.fast));
  EXPECT_TRUE(SameBits(y.exact.exact, x.exact.exact));
  EXPECT_EQ(y.exact.body_i, 3);
  EXPECT_EQ(y.exact.body_j, 11);
  EXPECT_EQ(y.exact.verdict, analysis::Verdict::kPass);
  EXPECT_EQ(y.exact.detail, x.exact.detail);
  ASSERT_EQ(y.path_d.size(), 4u);
  EXPECT_TRUE(std::isnan(y.path_d[1]));
  EXPECT_TRUE(SameBits(y.path_d[2], -0.0));
  EXPECT_TRUE(SameBits(y.path_d[3], 1e300));
  ASSERT_EQ(y.path_E.size(), 3u);
  EXPECT_TRUE(SameBits(y.path_E[1], INFINITY));
  EXPECT_EQ(y.distance_bound_status, analysis::DistanceBoundStatus::kInconclusive);
  for (auto [u, v] : {std::pair{x.distance_bound, y.distance_bound},
                      {x.distance_bound_ticks, y.distance_bound_ticks},
                      {x.distance_bound_time, y.distance_bound_time},
                      {x.sampled_min_distance, y.sampled_min_distance},
                      {x.bound_inconclusive_from, y.bound_inconclusive_from},
                      {x.bound_inconclusive_to, y.bound_inconclusive_to},
                      {x.bound_reintegration_gap, y.bound_reintegration_gap}})
    EXPECT_TRUE(SameBits(u, v)) << u << " " << v;
  EXPECT_TRUE(std::isnan(y.bound_violation_time));
  EXPECT_EQ(y.bound_intervals, 2500);
  EXPECT_EQ(y.bound_refined_intervals, 2325);
  EXPECT_EQ(y.bound_inconclusive_intervals, 1);
  EXPECT_EQ(y.bound_refine_samples, 13277);
  EXPECT_EQ(y.bound_refine_budget, 20000);
  EXPECT_EQ(y.bound_a3_checks, 258870);
  EXPECT_EQ(y.bound_a3_breaches, 3);

  ASSERT_EQ(b.falsification.size(), 1u);
  const analysis::FalsificationEvidence &f = a.falsification[0], &g = b.falsification[0];
  EXPECT_EQ(g.scenario, f.scenario);
  EXPECT_EQ(g.source, f.source);
  EXPECT_EQ(g.optimizer, analysis::Optimizer::kNelderMead);
  EXPECT_EQ(g.run, 3);
  EXPECT_EQ(g.seed, std::numeric_limits<uint64_t>::max() - 5);
  EXPECT_EQ(g.budget, 300);
  EXPECT_TRUE(g.falsified);
  EXPECT_EQ(g.simulations, 17);
  for (auto [u, v] : {std::pair{f.best_rho, g.best_rho}, {f.energy_margin, g.energy_margin},
                      {f.distance_margin, g.distance_margin}, {f.min_distance, g.min_distance},
                      {f.violation_probability_upper, g.violation_probability_upper},
                      {f.duration, g.duration}, {f.wall_time_s, g.wall_time_s}})
    EXPECT_TRUE(SameBits(u, v)) << u << " " << v;
  EXPECT_EQ(g.classification, analysis::Violation::kGuarantee);
  EXPECT_EQ(g.uniform_samples, 4);
  EXPECT_EQ(g.uniform_violations, 1);
  EXPECT_EQ(g.numerical_failures, 2);
  EXPECT_EQ(g.counterexample_file, f.counterexample_file);
  EXPECT_EQ(g.replay_command, f.replay_command);

  ASSERT_EQ(b.rates.size(), 1u);
  EXPECT_EQ(b.rates[0].rate, 141);
  EXPECT_TRUE(b.rates[0].probe);
  EXPECT_FALSE(b.rates[0].from_falsification);
  EXPECT_EQ(b.rates[0].simulations, 600);
  EXPECT_TRUE(SameBits(b.rates[0].best_rho, 0.0851));
  EXPECT_EQ(b.rates[0].classification, analysis::Violation::kNone);
  EXPECT_EQ(b.rates[0].uniform_samples, 300);
  EXPECT_TRUE(SameBits(b.rates[0].violation_probability_upper, 0.009936));
  EXPECT_EQ(b.figures, a.figures);
  EXPECT_EQ(b.experiments_table, a.experiments_table);
  EXPECT_EQ(b.skipped, a.skipped);
  EXPECT_EQ(b.log, a.log);
  // Written again, the same text: nothing dropped on the way.
  EXPECT_EQ(EvidencePartToJson(b).dump(), EvidencePartToJson(a).dump());
}

TEST(CertifyJournal, BadPartNamesWhereAndKey) {
  json j = EvidencePartToJson(SomePart());
  j["runs"][0]["method"] = "ap++";
  j["runs"][0]["invariants"][1]["verdict"] = "maybe";
  j["falsification"][0]["seed"] = -3;
  j["rates"][0].erase("rate");
  j["runs"][0]["path_d"][2] = "zero";
  try {
    EvidencePartFromJson(j, "out/certify_journal.jsonl:7");
    FAIL() << "accepted";
  } catch (const model::InputError& e) {
    std::string all;
    for (const auto& m : e.messages()) all += m + "\n";
    EXPECT_THAT(all, HasSubstr("out/certify_journal.jsonl:7: key runs[0].method = \"ap++\"; "
                               "must be a method name"));
    EXPECT_THAT(all, HasSubstr("key runs[0].invariants[1].verdict = \"maybe\""));
    EXPECT_THAT(all, HasSubstr("key falsification[0].seed = -3; must be an integer >= 0"));
    EXPECT_THAT(all, HasSubstr("key rates[0].rate missing"));
    EXPECT_THAT(all, HasSubstr("key runs[0].path_d[2] = \"zero\""));
    EXPECT_EQ(e.messages().size(), 5u) << all;
  }
  EXPECT_THROW(EvidencePartFromJson(json::array(), "w"), model::InputError);
}

TEST(CertifyJournal, HeaderMismatchNamesTheKey) {
  const json was = {{"journal", "apverify certify"}, {"format", 1}, {"command", "certify"},
                    {"config", {{"file", "a.yaml"}, {"name", "n"}, {"hash", "111"}}},
                    {"robot_hash", "r1"}, {"seed", 7},
                    {"options", {{"experiments", true}, {"rate_sweep", true}, {"plots", true}}},
                    {"version", "apverify 0.1.0 (commit abc)"}};
  EXPECT_TRUE(CertifyJournalMismatches(was, was).empty());
  json now = was;
  now["robot_hash"] = "r2";
  now["options"]["plots"] = false;
  now["version"] = "apverify 0.1.0 (commit def)";
  const auto diff = CertifyJournalMismatches(was, now);
  ASSERT_EQ(diff.size(), 3u);
  EXPECT_EQ(diff[0], "the robot's hash (its description and meshes): the journal's r1, now r2");
  EXPECT_THAT(diff[1], HasSubstr("option --no-plots (plots): the journal's true, now false"));
  EXPECT_THAT(diff[2], HasSubstr("the tool's version"));
  EXPECT_EQ(CertifyJournalMismatches(json::array(), now).size(), 1u);
}

}  // namespace
}  // namespace apverify::reports
