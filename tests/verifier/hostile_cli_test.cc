// The command line against hostile input (issue 15's cases): every one exits
// 2 within a second with a message naming the file and the key or the limit,
// under a hard 60 s guard.
#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/support/input_error.h"
#include "tests/support/run_command.h"
#include "tests/verifier/cli_fixture.h"

namespace apverify::verifier {
namespace {

using nlohmann::json;
using ::testing::HasSubstr;
namespace fs = std::filesystem;
using test::CommandResult;
using test::ReadFile;

class HostileInputTest : public CliTest {
 protected:
  // Runs `apverify ARGS` under a hard 60 s guard; expects exit 2, a message
  // holding each of `texts`, and the rejection within kRejectWithinS.
  void ExpectRejected(const std::string& args, const std::vector<std::string>& texts) {
    const auto start = std::chrono::steady_clock::now();
    const CommandResult r = test::RunCommand(
        std::string("timeout -s KILL 60 '") + APVERIFY_BIN + "' " + args,
        (dir_ / "stderr.txt").string());
    const double s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.out << r.err;
    for (const std::string& t : texts) EXPECT_THAT(r.err, HasSubstr(t)) << args;
    EXPECT_LT(s, test::kRejectWithinS) << args << " took " << s << " s";
  }
  // The shipped M545 with `from` replaced by `to`, written to NAME.
  std::string Edited(const std::string& name, const std::string& from, const std::string& to) {
    std::string text = ReadFile(Shipped());
    const size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p.string();
  }
  // A one-body-swap scenario on `robot` (the torque schedule mutant's keys).
  std::string ScenarioOn(const std::string& robot) {
    const fs::path p = dir_ / "scenario.yaml";
    std::ofstream(p) << "name: s\nrobot: " << robot << "\nduration: 1\n"
                     << "initial:\n  q: [0, 0.5, -0.2, 0.3, -0.6]\n"
                     << "controller:\n  type: torque_schedule\n  schedule:\n    points:\n"
                     << "      - {t: 0, f: [0, 41542, 8814, -5998, 1227]}\n"
                     << "method:\n  name: ap+\n";
    return p.string();
  }
};

// A collision box of 1e154 m: model check passed and simulate died in the
// exact tier (SIGSEGV in CGAL); both now exit 2 at the key.
TEST_F(HostileInputTest, HugeCollisionBox) {
  const std::string robot = Edited("huge.yaml", "box: {size: [2.1, 1.3, 0.65]}",
                                   "box: {size: [1e154, 1.3, 0.65]}");
  ExpectRejected("model check '" + robot + "'",
                 {"huge.yaml:36:", "bodies[0].collision[0].box.size[0] = 1e154",
                  "at most 20000 m"});
  ExpectRejected("simulate '" + ScenarioOn(robot) + "' --out '" + (dir_ / "sim").string() + "'",
                 {"huge.yaml:36:", "box.size[0] = 1e154"});
}

// A 30-byte OFF declaring 999,999,999 faces grew memory at 150 MB/s; a
// mesh that is /dev/zero, a link to /dev/urandom or a FIFO hung.
TEST_F(HostileInputTest, MeshBombsAndSpecialMeshFiles) {
  std::ofstream(dir_ / "bomb.off") << "OFF\n8 999999999 0\n0 0 0\n";
  const std::string robot = Edited("mesh.yaml", "box: {size: [2.1, 1.3, 0.65]}", "mesh: bomb.off");
  ExpectRejected("model check '" + robot + "'", {"bomb.off", "999999999"});
  fs::create_symlink("/dev/urandom", dir_ / "random.stl");
  ExpectRejected("model check '" + Edited("rnd.yaml", "box: {size: [2.1, 1.3, 0.65]}",
                                          "mesh: random.stl") + "'",
                 {"random.stl", "character device"});
  ASSERT_EQ(::mkfifo((dir_ / "pipe.obj").c_str(), 0600), 0);
  ExpectRejected("model check '" + Edited("fifo.yaml", "box: {size: [2.1, 1.3, 0.65]}",
                                          "mesh: pipe.obj") + "'",
                 {"pipe.obj", "FIFO"});
}

// robot: /dev/zero grew memory without end.
TEST_F(HostileInputTest, DevZeroAsTheRobot) {
  ExpectRejected("model check /dev/zero", {"/dev/zero", "character device"});
  ExpectRejected("simulate '" + ScenarioOn("/dev/zero") + "' --out '" + (dir_ / "sim").string() + "'",
                 {"scenario.yaml:2:8: robot = /dev/zero", "character device"});
}

// A counterexample nested 100,000 levels deep overflowed replay's stack; an
// accuracy of 0 aborted in Simbody; a duration of 1e308 exited 1 unnamed.
TEST_F(HostileInputTest, HostileCounterexamples) {
  const fs::path deep = dir_ / "deep.json";
  std::ofstream(deep) << std::string(100000, '[') << std::string(100000, ']');
  ExpectRejected("replay '" + deep.string() + "'", {"deep.json", "deeper than 16 levels"});
  const std::string mutant = std::string(APVERIFY_SCENARIO_DIR) + "/mutants/ap_plus_low_rate.yaml";
  const json valid = {
      {"format", "apverify-counterexample-1"}, {"version", "t"}, {"optimizer", "random"},
      {"seed", 1}, {"budget", 1}, {"simulation_index", 0},
      {"scenario", {{"path", mutant}, {"name", "m"}, {"method", "ap+"}, {"duration", 1},
                    {"control_rate", 10}, {"integrator_accuracy", 0}}},
      {"search_space", {{"control_points", 1}, {"interpolation", "linear"},
                        {"effort_fraction", 0.5}, {"center_on_gravity", true},
                        {"lower", {0, 0, 0, 0, 0}}, {"upper", {1, 1, 1, 1, 1}}}},
      {"x", {0.5, 0.5, 0.5, 0.5, 0.5}},
      {"control_points", {{{"t", 0}, {"f", {0, 0, 0, 0, 0}}}}},
      {"expected", {{"robustness", -1}, {"classification", "guarantee"}}}};
  std::ofstream(dir_ / "acc.json") << valid.dump();
  ExpectRejected("replay '" + (dir_ / "acc.json").string() + "'",
                 {"acc.json: key scenario.integrator_accuracy = 0", "must be > 0 and < 1"});
  json d = valid;
  d["scenario"]["integrator_accuracy"] = 1e-6;
  d["scenario"]["duration"] = 1e308;
  std::ofstream(dir_ / "dur.json") << d.dump();
  ExpectRejected("replay '" + (dir_ / "dur.json").string() + "'",
                 {"dur.json: key scenario.duration = 1e+308"});
  json k = valid;
  k["scenario"]["integrator_accuracy"] = 1e-6;
  k["search_space"]["control_points"] = 1e30;
  std::ofstream(dir_ / "k.json") << k.dump();
  ExpectRejected("replay '" + (dir_ / "k.json").string() + "'",
                 {"k.json: key search_space.control_points = 1e+30"});
}

// An --out that is a file, or under a file, was found only after the whole
// computation (exit 1): now exit 2 before any.
TEST_F(HostileInputTest, UnusableOutFolder) {
  const std::string scenario = std::string(APVERIFY_SCENARIO_DIR) + "/m545_joint_pd.yaml";
  const fs::path file = dir_ / "a_file";
  std::ofstream(file) << "x";
  ExpectRejected("simulate '" + scenario + "' --out '" + file.string() + "'",
                 {"--out = " + file.string(), "is a file, not a folder"});
  ExpectRejected("simulate '" + scenario + "' --out '" + (file / "sub").string() + "'",
                 {"--out = " + (file / "sub").string(), "cannot create the folder"});
  const std::string mutant = std::string(APVERIFY_SCENARIO_DIR) + "/mutants/ap_plus_low_rate.yaml";
  ExpectRejected("falsify '" + mutant + "' --out '" + file.string() + "'", {"--out = "});
  ExpectRejected("campaign '" + mutant + "' --out '" + file.string() + "'", {"--out = "});
  ExpectRejected("certify --no-plots --out '" + file.string() + "'", {"--out = "});
  ExpectRejected("check --out '" + file.string() + "'", {"--out = "});
  ExpectRejected("experiment 1 --no-plots --out '" + file.string() + "'", {"--out = "});
}

}  // namespace
}  // namespace apverify::verifier
