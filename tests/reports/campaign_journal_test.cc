// The campaign journal's record is exact (every number back bit for bit,
// the non-finite ones included), a journal cut short by a kill loses only
// its torn last line, and every other defect is reported with file, line
// and key.
#include "reports/campaign_journal.h"

#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "model/yaml_reader.h"

namespace apverify::reports {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

analysis::CampaignRun SomeRun() {
  analysis::CampaignRun run;
  run.scenario = 1;
  run.run = 7;
  run.seed = std::numeric_limits<uint64_t>::max() - 12;  // above int64's range
  run.wall_time_s = 0.1 + 0.2;                            // not a short decimal
  analysis::FalsifierResult& r = run.result;
  r.falsified = true;
  r.simulations = 42;
  r.first_violation_simulations = 17;
  r.violations = 3;
  r.classification = analysis::Violation::kGuarantee;
  r.uniform_samples = 5;
  r.violation_probability_upper = NAN;
  r.best.robustness.rho = -1.0 / 3.0;
  r.best.robustness.energy_margin = -1.0 / 3.0;
  r.best.robustness.distance_margin = INFINITY;
  r.best.robustness.min_distance = -INFINITY;
  r.best.robustness.broken = analysis::Margin::kEnergy;
  r.best.robustness.violation_time = 1.2345678901234567;
  r.best.max_saturation_ratio = 6.02214076e23;
  r.best.completed = true;
  return run;
}

TEST(CampaignJournal, RecordRoundTripsExactly) {
  const analysis::CampaignRun a = SomeRun();
  analysis::CampaignOptions o;
  o.search.budget = 9;
  // Through the text, as the journal and the ranks' messages carry it.
  const nlohmann::json j = nlohmann::json::parse(CampaignRunToJson("s", a).dump());
  const analysis::CampaignRun b = CampaignRunFromJson(j, "here", o);
  EXPECT_EQ(b.scenario, 1);
  EXPECT_EQ(b.run, 7);
  EXPECT_EQ(b.seed, a.seed);
  EXPECT_EQ(b.options.seed, a.seed);
  EXPECT_EQ(b.options.budget, 9);
  EXPECT_TRUE(SameBits(b.wall_time_s, a.wall_time_s));
  const analysis::FalsifierResult &x = a.result, &y = b.result;
  EXPECT_EQ(y.falsified, x.falsified);
  EXPECT_EQ(y.simulations, x.simulations);
  EXPECT_EQ(y.first_violation_simulations, x.first_violation_simulations);
  EXPECT_EQ(y.violations, x.violations);
  EXPECT_EQ(y.classification, x.classification);
  EXPECT_EQ(y.uniform_samples, x.uniform_samples);
  EXPECT_TRUE(std::isnan(y.violation_probability_upper));
  EXPECT_TRUE(SameBits(y.best.robustness.rho, x.best.robustness.rho));
  EXPECT_TRUE(SameBits(y.best.robustness.energy_margin, x.best.robustness.energy_margin));
  EXPECT_EQ(y.best.robustness.distance_margin, INFINITY);
  EXPECT_EQ(y.best.robustness.min_distance, -INFINITY);
  EXPECT_EQ(y.best.robustness.broken, analysis::Margin::kEnergy);
  EXPECT_TRUE(SameBits(y.best.robustness.violation_time, x.best.robustness.violation_time));
  EXPECT_TRUE(SameBits(y.best.max_saturation_ratio, x.best.max_saturation_ratio));
  EXPECT_TRUE(y.best.completed);
}

TEST(CampaignJournal, BadRecordNamesTheKeyAndTheRule) {
  nlohmann::json j = CampaignRunToJson("s", SomeRun());
  j["simulations"] = -4;
  j["best"]["broken_margin"] = "sideways";
  j.erase("falsified");
  try {
    CampaignRunFromJson(j, "f.jsonl:3", {});
    FAIL() << "accepted";
  } catch (const model::InputError& e) {
    const std::string all = ::testing::PrintToString(e.messages());
    EXPECT_THAT(all, HasSubstr("f.jsonl:3: key simulations = -4; must be an integer >= 0"));
    EXPECT_THAT(all, HasSubstr("f.jsonl:3: key best.broken_margin = \\\"sideways\\\""));
    EXPECT_THAT(all, HasSubstr("f.jsonl:3: key falsified missing"));
  }
}

class JournalFile : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ = (fs::temp_directory_path() /
             ("apverify_journal_test_" + std::to_string(::getpid()) + ".jsonl"))
                .string();
    header_ = {{"journal", "apverify campaign"}, {"format", 1},
               {"options", {{"runs", 2}}},
               {"inputs", nlohmann::json::array({{{"scenario", "s"}}})}};
  }
  void TearDown() override { fs::remove(path_); }
  std::string path_;
  nlohmann::json header_;
};

TEST_F(JournalFile, TornLastLineIsDroppedAndCutOnAppend) {
  analysis::CampaignRun run = SomeRun();
  run.scenario = 0;
  {
    JournalWriter w(path_, &header_);
    w.Append(CampaignRunToJson("s", run));
  }
  const long intact = static_cast<long>(fs::file_size(path_));
  std::ofstream(path_, std::ios::app) << "{\"scenario\": \"s\", \"ind";  // killed mid-write
  const Journal j = ReadJournal(path_);
  EXPECT_TRUE(j.torn_tail);
  EXPECT_EQ(j.valid_bytes, intact);
  ASSERT_EQ(j.records.size(), 1u);
  EXPECT_EQ(j.records[0]["run"], 7);
  // Resumed: the torn bytes cut, the next record on a line of its own.
  {
    JournalWriter w(path_, nullptr, j.valid_bytes);
    run.run = 8;
    w.Append(CampaignRunToJson("s", run));
  }
  const Journal k = ReadJournal(path_);
  EXPECT_FALSE(k.torn_tail);
  ASSERT_EQ(k.records.size(), 2u);
  EXPECT_EQ(k.records[1]["run"], 8);
  EXPECT_EQ(k.valid_bytes, static_cast<long>(fs::file_size(path_)));
}

TEST_F(JournalFile, RecordsOutsideTheHeaderAndBadLinesAreErrors) {
  {
    JournalWriter w(path_, &header_);
    analysis::CampaignRun run = SomeRun();
    run.scenario = 0;
    w.Append(CampaignRunToJson("s", run));
    run.scenario = 3;  // the header has one scenario
    w.Append(CampaignRunToJson("s", run));
  }
  try {
    ReadJournal(path_);
    FAIL() << "accepted";
  } catch (const model::InputError& e) {
    EXPECT_THAT(e.messages().front(),
                HasSubstr(":3: key index = 3; must name a scenario of the header (0 to 0)"));
  }
  std::ofstream(path_, std::ios::trunc) << header_.dump() << "\nnot json\n{}\n";
  try {
    ReadJournal(path_);
    FAIL() << "accepted";
  } catch (const model::InputError& e) {
    EXPECT_THAT(e.messages().front(), HasSubstr(":2: not a JSON line"));
  }
  std::ofstream(path_, std::ios::trunc) << "{\"something\": \"else\"}\n";
  EXPECT_THROW(ReadJournal(path_), model::InputError);
}

TEST(CampaignJournal, MismatchNamesTheFlag) {
  analysis::CampaignOptions a, b;
  b.search.budget = a.search.budget + 1;
  b.search.space.control_points = 5;
  b.search.threads = 8;  // results do not depend on it: not compared
  const auto diff = JournalMismatches(JournalHeader({}, a), JournalHeader({}, b));
  ASSERT_EQ(diff.size(), 2u) << ::testing::PrintToString(diff);
  EXPECT_THAT(::testing::PrintToString(diff), HasSubstr("option --budget (budget)"));
  EXPECT_THAT(::testing::PrintToString(diff), HasSubstr("option --control-points"));
  EXPECT_TRUE(JournalMismatches(JournalHeader({}, a), JournalHeader({}, a)).empty());
}

}  // namespace
}  // namespace apverify::reports
