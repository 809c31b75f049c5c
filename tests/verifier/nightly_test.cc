// Nightly campaigns end to end: under mpirun the outputs are one process's;
// a campaign killed (SIGKILL) or stopped (SIGTERM) midway and resumed gives
// the uninterrupted campaign's table, a resume with other options is
// refused naming the option; the corpus replays a mutant's counterexamples
// (still violating, then fixed once the mutant is corrected, stale when the
// horizon changed); `apverify history` draws three recorded nights and its
// page renders in headless Chromium with the figure decoded.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/support/background.h"
#include "tests/support/chromium.h"
#include "tests/support/run_command.h"

namespace apverify::verifier {
namespace {

using nlohmann::json;
using ::testing::HasSubstr;
namespace fs = std::filesystem;
using test::ReadFile;

const std::string kMutants = std::string(APVERIFY_SCENARIO_DIR) + "/mutants/";

// campaign.csv without its wall_time_s column (times differ run to run).
std::vector<std::string> TableWithoutTimes(const fs::path& csv) {
  std::istringstream in(ReadFile(csv.string()));
  std::vector<std::string> rows;
  std::string line;
  int drop = -1;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ls(line);
    std::string c;
    while (std::getline(ls, c, ',')) cells.push_back(c);
    if (!line.empty() && line.back() == ',') cells.push_back("");
    if (drop < 0)
      for (size_t i = 0; i < cells.size(); ++i)
        if (cells[i] == "wall_time_s") drop = static_cast<int>(i);
    if (drop >= 0 && drop < static_cast<int>(cells.size())) cells.erase(cells.begin() + drop);
    std::string joined;
    for (const std::string& x : cells) joined += x + ",";
    rows.push_back(joined);
  }
  return rows;
}

// summary.json without what differs between equal campaigns: times, the
// machine, the ranks and the runs resumed.
json WithoutTimes(json j) {
  if (j.is_object()) {
    json out = json::object();
    for (auto& [k, v] : j.items())
      if (k != "wall_time_s" && k != "date_utc" && k != "machine" && k != "ranks" &&
          k != "resumed_runs")
        out[k] = WithoutTimes(v);
    return out;
  }
  if (j.is_array())
    for (auto& v : j) v = WithoutTimes(v);
  return j;
}

json ReadJson(const fs::path& p) { return json::parse(ReadFile(p.string())); }

long Lines(const fs::path& p) {
  const std::string t = ReadFile(p.string());
  return static_cast<long>(std::count(t.begin(), t.end(), '\n'));
}

class NightlyTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("apverify_nightly_test_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ignored;
    if (!HasFailure()) fs::remove_all(dir_, ignored);
  }
  std::string Bin() const { return std::string("'") + APVERIFY_BIN + "'"; }
  test::CommandResult Apverify(const std::string& args) const {
    return test::RunCommand(Bin() + " " + args, (dir_ / "stderr.txt").string());
  }
  // A copy of a mutant in the test's folder (a suite of its own).
  fs::path Copy(const std::string& mutant, const std::string& folder) const {
    fs::create_directories(dir_ / folder);
    const fs::path p = dir_ / folder / mutant;
    fs::copy_file(kMutants + mutant, p, fs::copy_options::overwrite_existing);
    return p;
  }
  // `args` started in the background (stdout, stderr into files): its pid.
  pid_t Start(const std::string& args, const std::string& log) const {
    return test::StartInBackground(Bin() + " " + args, (dir_ / log).string());
  }
  // Waits until `journal` holds at least `lines` lines (header included).
  static bool WaitForLines(const fs::path& journal, long lines, double timeout_s) {
    return test::WaitFor([&] { return fs::exists(journal) && Lines(journal) >= lines; },
                         timeout_s);
  }
  static int Wait(pid_t pid, int* signal = nullptr) { return test::WaitForExit(pid, signal); }
  fs::path dir_;
};

// The acceptance test of distribution: 3 ranks (oversubscribed on a small
// machine) give one process's table, summary and counterexamples, after a
// first phase replaying a corpus.
TEST_F(NightlyTest, MpiRanksGiveTheSingleProcessOutputs) {
  if (std::system("command -v mpirun >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "mpirun (Debian package openmpi-bin) is missing";
  const fs::path list = dir_ / "suite.txt";
  std::ofstream(list) << kMutants << "ap_plus_low_rate.yaml\n"
                      << kMutants << "ap_plus_control.yaml\n";
  const std::string args = "campaign '" + list.string() +
                           "' --runs 3 --budget 5 --duration 2.5 --seed 11 --out ";
  // One process starts a corpus; the ranks replay a copy of it first (a
  // second collective phase) and add nothing.
  const auto one = Apverify(args + "'" + (dir_ / "one").string() + "' --corpus '" +
                            (dir_ / "corpus1").string() + "'");
  ASSERT_EQ(one.exit_code, 0) << one.err;
  fs::copy(dir_ / "corpus1", dir_ / "corpus3");
  // A protocol hang fails here in minutes, not at CI's timeout.
  const std::string mpirun = std::string("timeout 180 mpirun -np 3 --oversubscribe ") +
                             (::geteuid() == 0 ? "--allow-run-as-root " : "");
  const auto three = test::RunCommand(mpirun + Bin() + " " + args + "'" +
                                          (dir_ / "three").string() + "' --corpus '" +
                                          (dir_ / "corpus3").string() + "'",
                                      (dir_ / "mpi_stderr.txt").string());
  ASSERT_EQ(three.exit_code, 0) << three.err;
  // Rank 0 alone prints the summary and the progress, naming the ranks.
  EXPECT_EQ(std::count(three.out.begin(), three.out.end(), '\n'),
            std::count(one.out.begin(), one.out.end(), '\n'));
  EXPECT_THAT(three.err, HasSubstr("of 3]"));
  EXPECT_THAT(three.err, HasSubstr("[6/6 runs"));
  const auto a = TableWithoutTimes(dir_ / "one" / "campaign.csv");
  EXPECT_EQ(a.size(), 7u);  // header + 2 scenarios x 3 runs
  EXPECT_EQ(a, TableWithoutTimes(dir_ / "three" / "campaign.csv"));
  json s1 = ReadJson(dir_ / "one" / "summary.json");
  json s3 = ReadJson(dir_ / "three" / "summary.json");
  EXPECT_EQ(s3["ranks"], 3);
  const long found = s1["corpus"]["added"].get<long>();
  EXPECT_EQ(found, s1["scenarios"]["ap_plus_low_rate"]["falsified_runs"].get<long>());
  EXPECT_EQ(s3["corpus"]["replayed"].get<long>(), found);
  EXPECT_EQ(s3["corpus"]["still_violating"].get<long>(), found);
  EXPECT_EQ(s3["corpus"]["added"], 0);
  s1.erase("corpus");
  s3.erase("corpus");
  EXPECT_EQ(WithoutTimes(s1), WithoutTimes(s3));
  // The low-rate mutant falsifies: its counterexamples, byte for byte.
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir_ / "one" / "ap_plus_low_rate")) {
    const fs::path other = dir_ / "three" / "ap_plus_low_rate" / e.path().filename();
    ASSERT_TRUE(fs::exists(other)) << other;
    EXPECT_EQ(ReadFile(e.path().string()), ReadFile(other.string())) << e.path();
    ++files;
  }
  EXPECT_EQ(files, s1["scenarios"]["ap_plus_low_rate"]["falsified_runs"].get<int>());
}

// SIGKILL at any moment loses at most the run in flight; SIGTERM writes what
// is done and exits 3; --resume completes either to the uninterrupted table.
TEST_F(NightlyTest, KilledOrStoppedCampaignResumesToTheSameTable) {
  const fs::path control = Copy("ap_plus_control.yaml", "suite");
  const std::string args =
      "campaign '" + control.string() + "' --runs 4 --budget 5 --duration 2.5 --seed 3 ";
  const auto whole = Apverify(args + "--out '" + (dir_ / "whole").string() + "'");
  ASSERT_EQ(whole.exit_code, 0) << whole.err;
  const fs::path out = dir_ / "cut";
  const fs::path journal = out / "journal.jsonl";
  // Killed once the first run is journaled (header + 1 record).
  pid_t pid = Start(args + "--out '" + out.string() + "'", "first");
  ASSERT_TRUE(WaitForLines(journal, 2, 60));
  ::kill(pid, SIGKILL);
  int sig = 0;
  Wait(pid, &sig);
  ASSERT_EQ(sig, SIGKILL);
  const long kept = Lines(journal) - 1;
  ASSERT_GE(kept, 1);
  ASSERT_LT(kept, 4) << "the kill came after the last run: nothing to resume";
  EXPECT_FALSE(fs::exists(out / "campaign.csv"));  // killed: no table, never half of one
  // A record torn by the kill mid-write: dropped on resume.
  std::ofstream(journal, std::ios::app) << "{\"scenario\":\"ap_plus_con";
  // Resumed, then stopped by SIGTERM after one more run.
  pid = Start(args + "--resume '" + out.string() + "'", "second");
  ASSERT_TRUE(WaitForLines(journal, kept + 2, 60));
  ::kill(pid, SIGTERM);
  const int code = Wait(pid);
  const std::string err2 = ReadFile((dir_ / "second.err").string());
  EXPECT_THAT(err2, HasSubstr("cut short"));
  EXPECT_THAT(err2, HasSubstr("resuming"));
  const long done = Lines(journal) - 1;
  std::printf("killed after %ld of 4 runs, stopped by SIGTERM after %ld\n", kept, done);
  if (done < 4) {  // stopped before the end: the runs done are written, exit 3
    EXPECT_EQ(code, 3) << err2;
    EXPECT_THAT(err2, HasSubstr("interrupted by SIGTERM"));
    const json partial = ReadJson(out / "summary.json");
    EXPECT_EQ(partial["interrupted"]["runs_done"].get<long>(), done);
    EXPECT_EQ(partial["interrupted"]["signal"], "SIGTERM");
    EXPECT_EQ(static_cast<long>(TableWithoutTimes(out / "campaign.csv").size()), done + 1);
  }
  const auto last = Apverify(args + "--resume '" + out.string() + "'");
  ASSERT_EQ(last.exit_code, 0) << last.err;
  EXPECT_EQ(Lines(journal), 5);  // header + one record per run, none twice
  EXPECT_EQ(TableWithoutTimes(dir_ / "whole" / "campaign.csv"),
            TableWithoutTimes(out / "campaign.csv"));
  EXPECT_EQ(WithoutTimes(ReadJson(dir_ / "whole" / "summary.json")),
            WithoutTimes(ReadJson(out / "summary.json")));

  // Other options, other inputs, a journal that is not one: refused, exit 2,
  // naming what differs; the journal is left as it was.
  const std::string before = ReadFile(journal.string());
  auto r = Apverify("campaign '" + control.string() +
                    "' --runs 4 --budget 6 --duration 2.5 --seed 3 --resume '" + out.string() +
                    "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("option --budget (budget): the journal's 5, this campaign's 6"));
  r = Apverify("campaign '" + control.string() +
               "' --runs 4 --budget 5 --duration 2.5 --seed 4 --resume '" + out.string() + "'");
  EXPECT_THAT(r.err, HasSubstr("option --seed"));
  std::ofstream(control, std::ios::app) << "# edited\n";
  r = Apverify(args + "--resume '" + out.string() + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("scenario_hash"));
  EXPECT_EQ(ReadFile(journal.string()), before);
  std::ofstream(out / "journal.jsonl", std::ios::trunc) << before.substr(0, before.find('\n') + 1)
                                                        << "not json\n{}\n";
  r = Apverify(args + "--resume '" + out.string() + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("journal.jsonl:2: not a JSON line"));
}

// Three nights of a mutant with a corpus and a history: the second night
// replays the first night's counterexamples (all still violating, none added
// twice); the mutant corrected (its control rate restored), they are fixed;
// another horizon makes them stale. The history of the three nights is
// drawn and its page renders in Chromium with the figure decoded.
TEST_F(NightlyTest, CorpusReplaysAndHistoryOfThreeNights) {
  const fs::path mutant = Copy("ap_plus_low_rate.yaml", "suite");
  const fs::path corpus = dir_ / "corpus", history = dir_ / "nights.jsonl";
  const auto night = [&](int n, const std::string& budget) {
    return Apverify("campaign '" + (dir_ / "suite").string() + "' " + budget +
                    " --duration 2.5 --seed 5 --corpus '" + corpus.string() + "' --history '" +
                    history.string() + "' --out '" + (dir_ / ("night" + std::to_string(n))).string() +
                    "'");
  };
  auto r = night(1, "--runs 3 --budget 5");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json s1 = ReadJson(dir_ / "night1" / "summary.json");
  const long found = s1["scenarios"]["ap_plus_low_rate"]["falsified_runs"].get<long>();
  ASSERT_GE(found, 1);
  EXPECT_EQ(s1["corpus"]["replayed"], 0);
  EXPECT_EQ(s1["corpus"]["added"].get<long>(), found);
  const auto entries = [&] {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(corpus))
      if (e.path().extension() == ".json") names.push_back(e.path().filename().string());
    return names;
  };
  ASSERT_EQ(static_cast<long>(entries().size()), found);
  for (const std::string& name : entries())
    EXPECT_TRUE(std::regex_match(name, std::regex("ap_plus_low_rate-[0-9a-f]{16}\\.json"))) << name;

  r = night(2, "--runs 3 --budget 5");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json c2 = ReadJson(dir_ / "night2" / "summary.json")["corpus"];
  EXPECT_EQ(c2["replayed"].get<long>(), found);
  EXPECT_EQ(c2["still_violating"].get<long>(), found) << c2.dump(1);
  EXPECT_EQ(c2["added"], 0);  // the same seeds find the same inputs: no duplicates
  EXPECT_EQ(static_cast<long>(entries().size()), found);
  EXPECT_THAT(r.err, HasSubstr("still violating"));

  // Corrected: the control rate restored (the control case's 1000 Hz).
  std::string text = ReadFile(mutant.string());
  text = std::regex_replace(text, std::regex("control_rate: *10 "), "control_rate: 1000 ");
  ASSERT_NE(text, ReadFile(mutant.string()));
  std::ofstream(mutant) << text;
  r = night(3, "--runs 1 --budget 2");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json c3 = ReadJson(dir_ / "night3" / "summary.json")["corpus"];
  EXPECT_EQ(c3["fixed"].get<long>(), found) << c3.dump(1);
  EXPECT_EQ(c3["still_violating"], 0);
  EXPECT_THAT(c3["replays"][0]["controller_changes"][0].get<std::string>(),
              HasSubstr("control_rate: 10 -> 1000"));

  // Another horizon: stale, naming it (no history line for this one).
  r = Apverify("campaign '" + (dir_ / "suite").string() +
               "' --runs 1 --budget 1 --duration 2 --seed 5 --corpus '" + corpus.string() +
               "' --out '" + (dir_ / "night4").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json c4 = ReadJson(dir_ / "night4" / "summary.json")["corpus"];
  EXPECT_EQ(c4["stale"].get<long>(), found);
  EXPECT_THAT(c4["replays"][0]["stale"][0].get<std::string>(), HasSubstr("scenario.duration"));

  // The history: three lines; the marks recomputed here from their rates.
  ASSERT_EQ(Lines(history), 3);
  std::istringstream lines(ReadFile(history.string()));
  std::string line;
  std::vector<double> rates;
  while (std::getline(lines, line))
    rates.push_back(json::parse(line)["scenarios"]["ap_plus_low_rate"]["falsification_rate"]);
  const fs::path out = dir_ / "trend";
  r = Apverify("history '" + history.string() + "' --out '" + out.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json h = ReadJson(out / "history.json");
  ASSERT_EQ(h["nights"].size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    const json& s = h["nights"][i]["scenarios"]["ap_plus_low_rate"];
    const bool before = i > 0 && rates[i - 1] > 0;
    EXPECT_EQ(s["newly_falsified"].get<bool>(), rates[i] > 0 && !before) << i;
    EXPECT_EQ(s["fixed"].get<bool>(), rates[i] == 0 && before) << i;
  }
  EXPECT_GT(rates[0], 0);
  EXPECT_EQ(rates[2], 0);
  EXPECT_TRUE(fs::exists(out / "history.png"));

  // A bad line is bad input naming the line and the key.
  std::ofstream(history, std::ios::app) << "{\"scenarios\": {\"x\": {\"falsification_rate\": \"high\"}}}\n";
  r = Apverify("history '" + history.string() + "' --out '" + (dir_ / "bad").string() + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("nights.jsonl:4: key scenarios.x.falsification_rate = \"high\""));
  EXPECT_FALSE(fs::exists(dir_ / "bad"));

  if (!test::ChromiumAvailable()) GTEST_SKIP() << "chromium (Debian package chromium) is missing";
  const auto dom = test::ChromiumDom(fs::absolute(out / "history.html").string(),
                                     (dir_ / "chromium.txt").string());
  ASSERT_EQ(dom.exit_code, 0) << dom.err;
  int loaded = 0, images = 0;
  ASSERT_TRUE(test::PageCounts(dom.out, "data-images-loaded", &loaded, &images));
  EXPECT_EQ(images, 1);
  EXPECT_EQ(loaded, images) << "the figure did not decode";
  // The overview counts the marks found above.
  long newly = 0, fixed = 0;
  for (size_t i = 0; i < 3; ++i) {
    newly += rates[i] > 0 && !(i > 0 && rates[i - 1] > 0);
    fixed += rates[i] == 0 && i > 0 && rates[i - 1] > 0;
  }
  EXPECT_THAT(dom.out, HasSubstr("3 nights, 1 scenarios: " + std::to_string(newly) +
                                 " newly falsified, " + std::to_string(fixed) + " fixed"));
}

}  // namespace
}  // namespace apverify::verifier
