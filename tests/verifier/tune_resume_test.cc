// tune survives a kill: killed (SIGKILL) between two points of the
// trade-off, and again during the certification of the chosen point, each
// resumed with --resume gives the uninterrupted run's tune.json,
// fitted configs, Ceres summary and certification evidence (times aside);
// the killed folder has no tune.json and says what is missing; a resume
// with another option is refused naming it.
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <functional>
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
namespace fs = std::filesystem;
using test::ReadFile;

const std::string kTune = std::string(APVERIFY_TEST_DATA_DIR) + "/tune/resume.yaml";
// Its falsification runs take about a second each here: room for a kill.
const std::string kCertify = std::string(APVERIFY_TEST_DATA_DIR) + "/certify/resume.yaml";

using test::Replaced;

// A JSON output without what differs between equal runs (times, the
// machine), its folder spelled `as`.
json Normalized(const fs::path& file, const fs::path& out, const fs::path& as) {
  std::function<json(json)> strip = [&](json j) {
    if (j.is_object()) {
      json o = json::object();
      for (auto& [k, v] : j.items())
        if (k.find("wall") == std::string::npos && k != "provenance" && k.size() > 2 &&
            k.compare(k.size() - 2, 2, "_s") != 0 && k != "simulation_cpu_s")
          o[k] = strip(v);
      return o;
    }
    if (j.is_array())
      for (auto& v : j) v = strip(v);
    return j;
  };
  return strip(json::parse(Replaced(ReadFile(file.string()), out.string(), as.string())));
}

// Ceres's summary without its "Time (in seconds)" section.
std::string WithoutTimes(const std::string& summary) {
  const size_t a = summary.find("Time (in seconds):"), b = summary.find("Termination:");
  EXPECT_NE(a, std::string::npos);
  EXPECT_NE(b, std::string::npos);
  if (a == std::string::npos || b == std::string::npos || b < a) return summary;
  return summary.substr(0, a) + summary.substr(b);
}

long Lines(const fs::path& p) {
  const std::string t = ReadFile(p.string());
  return static_cast<long>(std::count(t.begin(), t.end(), '\n'));
}

class TuneResumeTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("apverify_tune_resume_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ignored;
    if (!HasFailure()) fs::remove_all(dir_, ignored);
  }
  std::string Bin() const { return std::string("'") + APVERIFY_BIN + "'"; }
  std::string Tune(const std::string& folder_flag, const fs::path& out) const {
    return Bin() + " tune '" + kTune + "' --no-plots --certify-config '" + kCertify + "' " +
           folder_flag + " '" + out.string() + "'";
  }
  test::CommandResult Run(const std::string& command) const {
    return test::RunCommand(command, (dir_ / "stderr.txt").string());
  }
  fs::path dir_;
};

TEST_F(TuneResumeTest, KilledInTheTradeoffAndInTheCertificationResumesToTheSameOutputs) {
  const fs::path whole = dir_ / "whole";
  const auto uninterrupted = Run(Tune("--out", whole));
  ASSERT_EQ(uninterrupted.exit_code, 1) << uninterrupted.err;  // the certification FAILs
  const fs::path out = dir_ / "cut";
  const fs::path journal = out / "tune_journal.jsonl";
  const std::string log = (dir_ / "first").string();
  // 1. Killed once the main stage and two trade-off points are journaled.
  pid_t pid = test::StartInBackground(Tune("--out", out), log);
  ASSERT_TRUE(test::WaitFor([&] { return fs::exists(journal) && Lines(journal) >= 4; }, 120, 5));
  ::kill(pid, SIGKILL);
  int sig = 0;
  test::WaitForExit(pid, &sig);
  ASSERT_EQ(sig, SIGKILL);
  const long kept = Lines(journal) - 1;
  ASSERT_LT(kept, 6) << "the kill came after the trade-off: nothing of it to resume";
  EXPECT_FALSE(fs::exists(out / "tune.json"));
  EXPECT_FALSE(fs::exists(out / "report.html"));
  const std::string note = ReadFile((out / "INCOMPLETE.txt").string());
  EXPECT_THAT(note, HasSubstr("has not finished"));
  EXPECT_THAT(note, HasSubstr("the metrics, the fit, the sweep and the falsification: done"));
  // The note follows each record (a kill between the two leaves it one behind).
  EXPECT_TRUE(note.find("trade-off: " + std::to_string(kept - 1) + " of 5 points") !=
                  std::string::npos ||
              note.find("trade-off: " + std::to_string(kept - 2) + " of 5 points") !=
                  std::string::npos)
      << note;
  EXPECT_THAT(note, HasSubstr("--resume"));

  // 2. Resumed, and killed again in the chosen point's certification.
  const std::string log2 = (dir_ / "second").string();
  pid = test::StartInBackground(Tune("--resume", out), log2);
  ASSERT_TRUE(test::WaitFor(
      [&] { return ReadFile(log2 + ".err").find("certify: falsification 6/8") != std::string::npos; },
      180, 2));
  ::kill(pid, SIGKILL);
  test::WaitForExit(pid, &sig);
  ASSERT_EQ(sig, SIGKILL);
  const std::string err2 = ReadFile(log2 + ".err");
  EXPECT_THAT(err2, HasSubstr("tune: resuming"));
  EXPECT_THAT(err2, HasSubstr(std::to_string(kept) + " stages from the journal"));
  EXPECT_THAT(err2, HasSubstr("[from the journal]"));
  EXPECT_FALSE(fs::exists(out / "tune.json"));
  EXPECT_FALSE(fs::exists(out / "certify/evidence.json"));
  EXPECT_TRUE(fs::exists(out / "certify/INCOMPLETE.txt"));

  // 3. Resumed to the end: the uninterrupted run's outputs.
  const auto last = Run(Tune("--resume", out));
  EXPECT_EQ(last.exit_code, uninterrupted.exit_code) << last.err;
  EXPECT_THAT(last.err, HasSubstr("certify: resuming"));
  EXPECT_EQ(Normalized(out / "tune.json", out, whole), Normalized(whole / "tune.json", whole, whole));
  EXPECT_EQ(Normalized(out / "certify/evidence.json", out, whole),
            Normalized(whole / "certify/evidence.json", whole, whole));
  EXPECT_EQ(WithoutTimes(ReadFile((out / "ceres_summary.txt").string())),
            WithoutTimes(ReadFile((whole / "ceres_summary.txt").string())));
  for (const char* f : {"fitted_certify.yaml", "fitted_falsify.yaml", "fitted_scenario.yaml"})
    EXPECT_EQ(Replaced(ReadFile((out / f).string()), out.string(), whole.string()),
              ReadFile((whole / f).string()))
        << f;
  EXPECT_FALSE(fs::exists(out / "INCOMPLETE.txt"));
  EXPECT_FALSE(fs::exists(out / "certify/INCOMPLETE.txt"));

  // Another option: refused, naming it.
  const auto other = Run(Bin() + " tune '" + kTune + "' --no-plots --no-certify --resume '" +
                         out.string() + "'");
  EXPECT_EQ(other.exit_code, 2);
  EXPECT_THAT(other.err, HasSubstr("option --no-certify (certify): the journal's true, now false"));
}

}  // namespace
}  // namespace apverify::verifier
