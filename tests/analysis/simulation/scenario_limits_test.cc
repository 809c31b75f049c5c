// Hostile scenarios (issue 15): rates and durations bounded, a rate that
// never ticks refused, denormals read as numbers, special files and
// duplicate keys refused; each a located InputError within a second.
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "analysis/simulation/scenario.h"
#include "analysis/simulation/simulator.h"
#include "model/yaml_reader.h"
#include "tests/support/input_error.h"

namespace apverify::analysis {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::Not;
using test::InputErrorOf;
namespace fs = std::filesystem;

const char* kScenario = R"(name: limits
duration: DURATION
control_rate: RATE
initial:
  q: [0, 0.5, -0.2, 0.3, -0.6]
controller:
  type: torque_schedule
  schedule:
    points:
      - {t: 0, f: [0, 41542, 8814, -5998, 1227]}
method:
  name: none
)";

std::string Scenario(const std::string& duration, const std::string& rate) {
  std::string t = kScenario;
  t.replace(t.find("DURATION"), 8, duration);
  t.replace(t.find("RATE"), 4, rate);
  return t;
}

std::string ErrorOf(const std::string& text) {
  return InputErrorOf([&] { ParseScenario("scenario.yaml", text); });
}

// The template loads; so do the bounds themselves.
TEST(ScenarioLimits, TemplateLoads) {
  EXPECT_NO_THROW(ParseScenario("s.yaml", Scenario("2", "1000")));
  EXPECT_NO_THROW(ParseScenario("s.yaml", Scenario("3600", "100000")));
  EXPECT_NO_THROW(ParseScenario("s.yaml", Scenario("2", "0.5")));  // one tick in 2 s
}

// A control_rate below 1/duration reported "completed" with 0 s simulated.
TEST(ScenarioLimits, RateBelowOnePerDurationIsRefused) {
  EXPECT_THAT(ErrorOf(Scenario("2", "0.1")),
              AllOf(HasSubstr("scenario.yaml:3:15: control_rate = 0.1"),
                    HasSubstr("must be at least 1/duration = 0.5 Hz")));
}

// 1e-320 was "must be a number": it is one, and too slow a rate.
TEST(ScenarioLimits, DenormalRateIsANumber) {
  const std::string m = ErrorOf(Scenario("2", "1e-320"));
  EXPECT_THAT(m, AllOf(HasSubstr("control_rate = 1e-320"), HasSubstr("1/duration"),
                       Not(HasSubstr("must be a number"))));
}

// A rate of 1e12 Hz ran until the wall-clock limit; a duration of 1e308 s
// exited without naming the key.
TEST(ScenarioLimits, RateAndDurationAreBounded) {
  EXPECT_THAT(ErrorOf(Scenario("2", "1e12")),
              AllOf(HasSubstr("control_rate = 1e12"), HasSubstr("at most 100000 Hz")));
  EXPECT_THAT(ErrorOf(Scenario("1e308", "1000")),
              AllOf(HasSubstr("scenario.yaml:2:11: duration = 1e308"), HasSubstr("3600 s")));
}

// Duplicate keys in a scenario are refused at the second.
TEST(ScenarioLimits, DuplicateKeysAreRefused) {
  const std::string t = Scenario("2", "1000") + "duration: 5\n";
  EXPECT_THAT(ErrorOf(t), AllOf(HasSubstr("scenario.yaml:13:1: duration"),
                                HasSubstr("duplicate key")));
}

// robot: /dev/zero grew memory without end; a FIFO as the scenario or the
// robot hung. Both refused, naming the file.
TEST(ScenarioLimits, SpecialFilesAreRefused) {
  std::string t = Scenario("2", "1000");
  t.replace(t.find("duration:"), 0, "robot: /dev/zero\n");
  EXPECT_THAT(ErrorOf(t), AllOf(HasSubstr("robot = /dev/zero"), HasSubstr("'/dev/zero'"),
                                HasSubstr("character device")));
  const fs::path dir = fs::path(::testing::TempDir()) / "apverify_scenario_limits";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string fifo = (dir / "robot.yaml").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  t = Scenario("2", "1000");
  t.replace(t.find("duration:"), 0, "robot: robot.yaml\n");
  const std::string scenario = (dir / "scenario.yaml").string();
  std::ofstream(scenario) << t;
  EXPECT_THAT(InputErrorOf([&] { LoadScenario(scenario); }),
              AllOf(HasSubstr(fifo), HasSubstr("FIFO")));
  EXPECT_THAT(InputErrorOf([&] { LoadScenario(fifo); }), AllOf(HasSubstr(fifo), HasSubstr("FIFO")));
  fs::remove_all(dir);
}

// trace.csv held "nan" in every row of a run without a tracked point (and
// "inf" for a d* without pairs): a non-finite value is an empty field.
TEST(CsvOutputs, NonFiniteValuesAreEmptyFields) {
  TraceRow row;
  row.t = 0.5;
  for (Eigen::VectorXd* v : {&row.q, &row.qdot, &row.f_o, &row.f, &row.f_applied})
    *v = Eigen::VectorXd::Constant(1, 2.0);
  row.q[0] = NAN;
  row.diag.d_star = INFINITY;
  const std::string csv = TraceToCsv({"j"}, {row});
  for (const char* word : {"nan", "inf", "NaN", "Inf"}) EXPECT_THAT(csv, Not(HasSubstr(word)));
  const std::string data = csv.substr(csv.find('\n') + 1);
  EXPECT_EQ(data.rfind("0.5,,2,", 0), 0u) << data;  // t, q (NaN: empty), qdot
}

}  // namespace
}  // namespace apverify::analysis
