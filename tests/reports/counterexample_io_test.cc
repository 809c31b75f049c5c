// The counterexample reader (issue 15): a counterexample file is an input
// and gets the scenario loader's strictness. Each hostile file is rebuilt
// from the report; each gives an InputError naming the file and the key or
// the limit, within a second.
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "reports/counterexample_io.h"
#include "tests/support/input_error.h"

namespace apverify::reports {
namespace {

using nlohmann::json;
using ::testing::AllOf;
using ::testing::HasSubstr;
using test::InputErrorOf;
namespace fs = std::filesystem;

class CounterexampleIo : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) /
           ("apverify_cex_" + std::string(
                                  ::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // A valid counterexample: 2 control points of 5 torques.
  static analysis::Counterexample Valid() {
    analysis::Counterexample c;
    c.scenario_path = "scenario.yaml";
    c.scenario_name = "s";
    c.duration = 2;
    c.control_rate = 1000;
    c.integrator_accuracy = 1e-6;
    c.version = "test";
    c.budget = 10;
    c.space.control_points = 2;
    c.lower = Eigen::VectorXd::Constant(5, -1);
    c.upper = Eigen::VectorXd::Constant(5, 1);
    c.x = Eigen::VectorXd::Constant(10, 0.5);
    c.times = {0, 1};
    c.torques = {Eigen::VectorXd::Zero(5), Eigen::VectorXd::Zero(5)};
    c.expected_rho = -0.1;
    c.scenario_hash = "fnv1a64:0123456789abcdef";
    c.robot_hash = "fnv1a64:fedcba9876543210";
    c.params_hash = "fnv1a64:00112233aabbccdd";
    return c;
  }
  std::string Write(const std::string& text, const std::string& name = "cex.json") const {
    const std::string p = (dir_ / name).string();
    std::ofstream(p) << text;
    return p;
  }
  // The error of reading `j` (with one field changed), "" if it reads.
  std::string ErrorOf(const json& j) const {
    const std::string p = Write(j.dump());
    return InputErrorOf([&] { ReadCounterexample(p); });
  }
  static json ValidJson() { return CounterexampleToJson(Valid()); }

  fs::path dir_;
};

// The valid file reads back.
TEST_F(CounterexampleIo, ValidReadsBack) {
  const std::string p = Write(ValidJson().dump());
  const analysis::Counterexample c = ReadCounterexample(p);
  EXPECT_EQ(c.space.control_points, 2);
  EXPECT_EQ(c.x.size(), 10);
  EXPECT_EQ(c.control_rate, 1000);
}

// A counterexample with one input hash deleted (or emptied) skipped that
// input's stale check on replay (issue 34): each is required, by name.
TEST_F(CounterexampleIo, EveryInputHashIsRequired) {
  for (const char* field : {"scenario_hash", "robot_hash", "params_hash"}) {
    json j = ValidJson();
    j["inputs"].erase(field);
    EXPECT_THAT(ErrorOf(j), AllOf(HasSubstr("cex.json: key inputs."), HasSubstr(field),
                                  HasSubstr("is missing")))
        << field;
    j = ValidJson();
    j["inputs"][field] = "";
    EXPECT_THAT(ErrorOf(j), AllOf(HasSubstr(std::string("key inputs.") + field + " = \"\""),
                                  HasSubstr("must be the input's hash")))
        << field;
  }
  json j = ValidJson();
  j.erase("inputs");
  EXPECT_THAT(ErrorOf(j), HasSubstr("cex.json: key inputs is missing"));
}

// 100,000 levels of nesting overflowed the stack (a dump() on the error path
// and a copy of control_points): refused while parsing, naming the limit.
TEST_F(CounterexampleIo, DeepNestingIsRefused) {
  const std::string deep = std::string(100000, '[') + std::string(100000, ']');
  std::string m = InputErrorOf([&] { ReadCounterexample(Write(deep)); });
  EXPECT_THAT(m, AllOf(HasSubstr("cex.json"), HasSubstr("deeper than 16 levels")));
  // The same inside a valid file's control_points.
  std::string text = ValidJson().dump();
  text.replace(text.find("\"control_points\":["), 18,
               "\"control_points\":[" + std::string(50000, '[') + std::string(50000, ']') + ",");
  m = InputErrorOf([&] { ReadCounterexample(Write(text)); });
  EXPECT_THAT(m, HasSubstr("deeper than 16 levels"));
}

// An integrator accuracy of 0, < 0 or > 1 aborted in Simbody's setAccuracy.
TEST_F(CounterexampleIo, IntegratorAccuracyIsInZeroOne) {
  for (double a : {0.0, -1e-6, 1.0, 2.0}) {
    json j = ValidJson();
    j["scenario"]["integrator_accuracy"] = a;
    EXPECT_THAT(ErrorOf(j), AllOf(HasSubstr("cex.json: key scenario.integrator_accuracy"),
                                  HasSubstr("must be > 0 and < 1")))
        << a;
  }
}

// control_rate: negative said "not reproduced", 1e12 ran to the wall-clock
// limit, one below 1/duration simulated nothing.
TEST_F(CounterexampleIo, ControlRateIsChecked) {
  for (double r : {-5.0, 1e12, 0.1}) {
    json j = ValidJson();
    j["scenario"]["control_rate"] = r;
    EXPECT_THAT(ErrorOf(j), HasSubstr("cex.json: key scenario.control_rate")) << r;
  }
  json j = ValidJson();
  j["scenario"]["control_rate"] = 0;  // continuous: replay checks the scenario's
  EXPECT_NO_THROW(ReadCounterexample(Write(j.dump())));
}

// A duration of 1e308 exited 1 without naming the key; 0 and < 0 too.
TEST_F(CounterexampleIo, DurationIsFiniteAndBounded) {
  for (double d : {1e308, 0.0, -1.0, 3601.0}) {
    json j = ValidJson();
    j["scenario"]["duration"] = d;
    EXPECT_THAT(ErrorOf(j), AllOf(HasSubstr("cex.json: key scenario.duration"),
                                  HasSubstr("at most 3600 s")))
        << d;
  }
}

// control_points: 1e30 went through an undefined float-to-int cast; 2.5, 0
// and -3 are no counts either. Integers are read without a cast.
TEST_F(CounterexampleIo, IntegersAreWholeAndInRange) {
  for (const json& v : {json(1e30), json(2.5), json(0), json(-3), json("2")}) {
    json j = ValidJson();
    j["search_space"]["control_points"] = v;
    EXPECT_THAT(ErrorOf(j), AllOf(HasSubstr("key search_space.control_points"),
                                  HasSubstr("must be a whole number in [1, 10000]")))
        << v;
  }
  json j = ValidJson();
  j["seed"] = -1;
  EXPECT_THAT(ErrorOf(j), HasSubstr("key seed = -1"));
  j = ValidJson();
  j["budget"] = 1e300;
  EXPECT_THAT(ErrorOf(j), HasSubstr("key budget = 1e+300"));
}

// The search space's rules and the bounds' order are the falsifier's own.
TEST_F(CounterexampleIo, SearchSpaceIsValidated) {
  json j = ValidJson();
  j["search_space"]["effort_fraction"] = 7;
  EXPECT_THAT(ErrorOf(j), AllOf(HasSubstr("key search_space.effort_fraction = 7"),
                                HasSubstr("must be > 0 and <= 1")));
  j = ValidJson();
  j["search_space"]["lower"][2] = 3;
  EXPECT_THAT(ErrorOf(j), HasSubstr("key search_space.lower[2] = 3; must not be above upper"));
  j = ValidJson();
  j["x"][3] = "half";
  EXPECT_THAT(ErrorOf(j), HasSubstr("key x[3] = \"half\"; must be a number"));
  j = ValidJson();
  j["control_points"][0]["t"] = -1;
  EXPECT_THAT(ErrorOf(j), HasSubstr("key control_points[0].t = -1"));
}

// A denormal is a number in a counterexample too.
TEST_F(CounterexampleIo, DenormalsAreNumbers) {
  json j = ValidJson();
  j["expected"]["robustness"] = 1e-320;
  const analysis::Counterexample c = ReadCounterexample(Write(j.dump()));
  EXPECT_EQ(c.expected_rho, 1e-320);
}

// /dev/zero, a FIFO and a 10 GB file are refused without reading them.
TEST_F(CounterexampleIo, SpecialAndHugeFilesAreRefused) {
  EXPECT_THAT(InputErrorOf([] { ReadCounterexample("/dev/zero"); }),
              AllOf(HasSubstr("/dev/zero"), HasSubstr("character device")));
  const std::string fifo = (dir_ / "fifo.json").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_THAT(InputErrorOf([&] { ReadCounterexample(fifo); }),
              AllOf(HasSubstr(fifo), HasSubstr("FIFO")));
  const std::string big = (dir_ / "big.json").string();
  const int fd = ::open(big.c_str(), O_WRONLY | O_CREAT, 0600);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::ftruncate(fd, off_t{10} << 30), 0);
  ::close(fd);
  EXPECT_THAT(InputErrorOf([&] { ReadCounterexample(big); }),
              AllOf(HasSubstr(big), HasSubstr("over the limit")));
}

}  // namespace
}  // namespace apverify::reports
