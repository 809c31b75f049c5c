// certify survives a kill and spreads over an MPI job: killed (SIGKILL)
// during the scenario suite, the falsification and the control-rate search,
// each run resumed with --resume gives the uninterrupted run's evidence.json
// and counterexamples (times aside); the interrupted folder has no verdict
// and says what is missing; a resume with another config, another folder or
// no journal is refused naming the key; under mpirun -np 3 the falsification
// runs spread over the ranks give one process's evidence and files.
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/support/background.h"
#include "tests/support/run_command.h"

namespace apverify::verifier {
namespace {

using nlohmann::json;
using ::testing::HasSubstr;
using ::testing::Not;
namespace fs = std::filesystem;
using test::ReadFile;

// Two suite scenarios, the experiments, 8 falsification runs (4 on the
// low-rate mutant, which falsify) and a rate search with two bisection probes.
const std::string kConfig = std::string(APVERIFY_TEST_DATA_DIR) + "/certify/resume.yaml";
const std::string kQuick = std::string(APVERIFY_TEST_DATA_DIR) + "/certify/quick.yaml";

using test::Replaced;

// evidence.json without what differs between equal runs: times, the machine.
json WithoutTimes(json j) {
  if (j.is_object()) {
    json out = json::object();
    for (auto& [k, v] : j.items())
      if (k != "wall_time_s" && k != "provenance") out[k] = WithoutTimes(v);
    return out;
  }
  if (j.is_array())
    for (auto& v : j) v = WithoutTimes(v);
  return j;
}

// Every file under OUT/counterexamples, by name, with OUT spelled `as` (a
// counterexample names its own file) and without its digest line (a hash
// of the content, hence of that name).
std::map<std::string, std::string> Counterexamples(const fs::path& out, const fs::path& as) {
  std::map<std::string, std::string> files;
  if (!fs::exists(out / "counterexamples")) return files;
  for (const auto& e : fs::directory_iterator(out / "counterexamples")) {
    const std::string text = Replaced(ReadFile(e.path().string()), out.string(), as.string());
    std::string kept, line;
    std::istringstream in(text);
    while (std::getline(in, line))
      if (line.find("\"digest\"") == std::string::npos) kept += line + "\n";
    files[e.path().filename().string()] = kept;
  }
  return files;
}

// The units of a journal, in order.
std::vector<std::string> Units(const fs::path& journal) {
  std::vector<std::string> units;
  std::ifstream in(journal);
  std::string line;
  std::getline(in, line);  // the header
  while (std::getline(in, line)) units.push_back(json::parse(line)["unit"].get<std::string>());
  return units;
}

long Count(const std::vector<std::string>& units, const std::string& prefix) {
  return std::count_if(units.begin(), units.end(),
                       [&](const std::string& u) { return u.rfind(prefix, 0) == 0; });
}

class CertifyResumeTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("apverify_certify_resume_" + std::to_string(::getpid()) + "_" + info->name());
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
  std::string Certify(const std::string& config, const fs::path& out) const {
    return "certify '" + config + "' --no-plots --out '" + out.string() + "'";
  }
  fs::path dir_;
};

TEST_F(CertifyResumeTest, KilledInEachStageResumesToTheUninterruptedEvidence) {
  const auto whole = Apverify(Certify(kConfig, dir_ / "whole"));
  ASSERT_EQ(whole.exit_code, 1) << whole.err;  // the low-rate mutant is falsified
  const json expected = WithoutTimes(json::parse(ReadFile((dir_ / "whole/evidence.json").string())));
  const auto expected_cx = Counterexamples(dir_ / "whole", dir_ / "whole");
  ASSERT_GE(expected_cx.size(), 8u);  // 4 runs and a rate, each .json and .scenario.yaml
  ASSERT_EQ(expected["falsification"].size(), 8u);

  struct Point {
    const char* name;
    const char* line;  // the log line of the unit in flight at the kill
    long suite, falsification, rates;  // units journaled by then
  };
  // Each line announces a unit that takes 0.2 s or more here.
  const Point points[] = {{"suite", "certify: scenario 2/2: m545_joint_pd", 1, 0, 0},
                          {"falsification", "certify: falsification 6/8", 2, 5, 0},
                          {"rate search", "certify: control-rate search: rate 1000 Hz", 2, 8, 1}};
  for (const Point& p : points) {
    SCOPED_TRACE(p.name);
    const fs::path out = dir_ / ("cut_" + std::string(p.name).substr(0, 4));
    const std::string log = (dir_ / ("log_" + std::string(p.name).substr(0, 4))).string();
    const pid_t pid = test::StartInBackground(Bin() + " " + Certify(kConfig, out), log);
    ASSERT_TRUE(test::WaitFor(
        [&] { return ReadFile(log + ".err").find(p.line) != std::string::npos; }, 120, 2));
    ::kill(pid, SIGKILL);
    int sig = 0;
    test::WaitForExit(pid, &sig);
    ASSERT_EQ(sig, SIGKILL);
    // Killed: no verdict anywhere, and a note saying so and how to finish.
    EXPECT_FALSE(fs::exists(out / "evidence.json"));
    EXPECT_FALSE(fs::exists(out / "report.html"));
    EXPECT_FALSE(fs::exists(out / "junit.xml"));
    const std::string note = ReadFile((out / "INCOMPLETE.txt").string());
    EXPECT_THAT(note, HasSubstr("has not finished: there is no verdict"));
    EXPECT_THAT(note, HasSubstr("--resume"));
    EXPECT_THAT(note, HasSubstr("Missing"));
    const std::vector<std::string> units = Units(out / "certify_journal.jsonl");
    EXPECT_EQ(Count(units, "suite/"), p.suite);
    EXPECT_EQ(Count(units, "falsification/"), p.falsification);
    EXPECT_EQ(Count(units, "rate/"), p.rates);
    EXPECT_THAT(note, HasSubstr("scenario suite: " + std::to_string(p.suite) + " of 2 runs"));
    EXPECT_THAT(note,
                HasSubstr("falsification: " + std::to_string(p.falsification) + " of 8 runs"));

    const auto resumed = Apverify("certify '" + kConfig + "' --no-plots --resume '" +
                                  out.string() + "'");
    EXPECT_EQ(resumed.exit_code, whole.exit_code) << resumed.err;
    EXPECT_THAT(resumed.err, HasSubstr("resuming"));
    EXPECT_THAT(resumed.err, HasSubstr(std::to_string(units.size()) + " units from the journal"));
    const json got = WithoutTimes(json::parse(ReadFile((out / "evidence.json").string())));
    // The replay commands name the folder: equal once it is named alike.
    EXPECT_EQ(json::parse(Replaced(got.dump(), out.string(), (dir_ / "whole").string())),
              expected);
    EXPECT_EQ(Counterexamples(out, dir_ / "whole"), expected_cx);
    EXPECT_FALSE(fs::exists(out / "INCOMPLETE.txt"));
  }
}

TEST_F(CertifyResumeTest, ResumeIsRefusedForAnotherConfigFolderOrNoJournal) {
  // The quick config, its scenario paths made absolute, in the test's folder.
  std::string text = ReadFile(kQuick);
  const std::string rel = "../../../analysis/scenarios";
  text = Replaced(text, rel, APVERIFY_SCENARIO_DIR);
  const fs::path config = dir_ / "quick.yaml";
  std::ofstream(config) << text;
  const fs::path out = dir_ / "out";
  const auto first = Apverify(Certify(config.string(), out));
  ASSERT_EQ(first.exit_code, 0) << first.err;
  const std::string evidence = ReadFile((out / "evidence.json").string());

  // A finished run resumed computes nothing and gives its evidence again.
  const auto again = Apverify("certify '" + config.string() + "' --no-plots --resume '" +
                              out.string() + "'");
  ASSERT_EQ(again.exit_code, 0) << again.err;
  // The suite, the experiments, the falsification run, two rates and the
  // self-check of the slowest clean one.
  EXPECT_THAT(again.err, HasSubstr("6 units from the journal"));
  EXPECT_THAT(again.err, HasSubstr("falsification: 1 of 1 runs from the journal"));
  // No experiment, no rate search started (their start lines are not journaled).
  EXPECT_THAT(again.err, Not(HasSubstr("(AP and AP+)")));
  EXPECT_THAT(again.err, Not(HasSubstr("control-rate search: rate ")));
  EXPECT_EQ(WithoutTimes(json::parse(ReadFile((out / "evidence.json").string()))),
            WithoutTimes(json::parse(evidence)));

  // The config edited (another seed): refused, naming the keys, the folder left alone.
  const std::string before = ReadFile((out / "evidence.json").string());
  std::string edited = text;
  edited.replace(edited.find("seed: 7"), 7, "seed: 8");
  std::ofstream(config) << edited;
  const auto changed = Apverify("certify '" + config.string() + "' --no-plots --resume '" +
                                out.string() + "'");
  EXPECT_EQ(changed.exit_code, 2);
  EXPECT_THAT(changed.err, HasSubstr("certify_journal.jsonl: the config's hash"));
  EXPECT_THAT(changed.err, HasSubstr("the seed: the journal's 7, now 8"));
  EXPECT_EQ(ReadFile((out / "evidence.json").string()), before);
  // Another stage set: check resuming certify's folder.
  const auto check = Apverify("check '" + config.string() + "' --resume '" + out.string() + "'");
  EXPECT_EQ(check.exit_code, 2);
  EXPECT_THAT(check.err, HasSubstr("the command: the journal's certify, now check"));
  // --out naming another folder than --resume.
  const auto both = Apverify("certify '" + config.string() + "' --no-plots --resume '" +
                             out.string() + "' --out '" + (dir_ / "other").string() + "'");
  EXPECT_EQ(both.exit_code, 2);
  EXPECT_THAT(both.err, HasSubstr("a resumed certify writes into the folder it resumes"));
  // A folder without a journal.
  fs::create_directories(dir_ / "empty");
  const auto none = Apverify("certify '" + config.string() + "' --no-plots --resume '" +
                             (dir_ / "empty").string() + "'");
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_THAT(none.err, HasSubstr("no journal"));
}

TEST_F(CertifyResumeTest, MpiRanksGiveTheSingleProcessEvidence) {
  if (std::system("command -v mpirun >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "mpirun (Debian package openmpi-bin) is missing";
  const auto one = Apverify(Certify(kConfig, dir_ / "one"));
  ASSERT_EQ(one.exit_code, 1) << one.err;
  // A protocol hang fails here in minutes, not at CI's timeout.
  const std::string mpirun = std::string("timeout 180 mpirun -np 3 --oversubscribe ") +
                             (::geteuid() == 0 ? "--allow-run-as-root " : "");
  const auto three = test::RunCommand(mpirun + Bin() + " " + Certify(kConfig, dir_ / "three"),
                                      (dir_ / "mpi_stderr.txt").string());
  ASSERT_EQ(three.exit_code, 1) << three.err;
  EXPECT_THAT(three.err, HasSubstr("[8/8 falsification runs"));
  EXPECT_THAT(three.err, HasSubstr("of 3]"));
  const std::string text = Replaced(ReadFile((dir_ / "three/evidence.json").string()),
                                    (dir_ / "three").string(), (dir_ / "one").string());
  EXPECT_EQ(WithoutTimes(json::parse(text)),
            WithoutTimes(json::parse(ReadFile((dir_ / "one/evidence.json").string()))));
  const auto cx1 = Counterexamples(dir_ / "one", dir_ / "one");
  EXPECT_GE(cx1.size(), 8u);
  EXPECT_EQ(Counterexamples(dir_ / "three", dir_ / "one"), cx1);
}

}  // namespace
}  // namespace apverify::verifier
