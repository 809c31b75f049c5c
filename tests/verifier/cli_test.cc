// End-to-end tests of the apverify command line: the binary is run as a user
// would run it, and its exit codes, text and JSON output are checked.
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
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
using ::testing::Not;
namespace fs = std::filesystem;

using test::CommandResult;
using test::ReadFile;

// The subcommands listed under "Subcommands:" in a help text.
std::vector<std::string> Subcommands(const std::string& help) {
  std::vector<std::string> names;
  std::istringstream in(help);
  std::string line;
  bool listing = false;
  while (std::getline(in, line)) {
    if (line.rfind("Subcommands:", 0) == 0) {
      listing = true;
    } else if (listing) {
      if (line.empty()) break;
      std::istringstream words(line);
      std::string name;
      if (words >> name) names.push_back(name);
    }
  }
  return names;
}

// --help exits 0 with the usage, the subcommands and the exit codes, and every
// subcommand's (and sub-subcommand's) --help exits 0 with its usage and purpose.
TEST_F(CliTest, HelpOfEveryCommand) {
  const CommandResult top = Apverify("--help");
  EXPECT_EQ(top.exit_code, 0) << top.err;
  EXPECT_THAT(top.out, HasSubstr("Usage:"));
  EXPECT_THAT(top.out, HasSubstr("Exit codes: 0"));
  const std::vector<std::string> commands = Subcommands(top.out);
  EXPECT_THAT(commands, ::testing::IsSupersetOf({"model", "distance"}));
  std::vector<std::string> all;
  for (const std::string& c : commands) {
    all.push_back(c);
    const CommandResult r = Apverify(c + " --help");
    for (const std::string& sub : Subcommands(r.out)) all.push_back(c + " " + sub);
  }
  EXPECT_THAT(all, ::testing::IsSupersetOf({"model show", "model check", "model pairs"}));
  for (const std::string& c : all) {
    const CommandResult r = Apverify(c + " --help");
    EXPECT_EQ(r.exit_code, 0) << c << ": " << r.err;
    EXPECT_THAT(r.out, HasSubstr("Usage:")) << c;
    EXPECT_THAT(r.out, HasSubstr(c + " [OPTIONS]")) << c;
    // The first line says what the command does.
    EXPECT_GT(r.out.substr(0, r.out.find('\n')).size(), 10u) << c << ":\n" << r.out;
  }
  const CommandResult distance = Apverify("distance --help");
  for (const char* option : {"--q", "--backend", "--robot", "--d0", "--json"})
    EXPECT_THAT(distance.out, HasSubstr(option));
  const CommandResult pairs = Apverify("model pairs --help");
  for (const char* option : {"--sample", "--seed", "--d0", "--json"})
    EXPECT_THAT(pairs.out, HasSubstr(option));
}

// Without a subcommand, or with an unknown one, the tool exits 2 (bad input);
// --version exits 0.
TEST_F(CliTest, MissingOrUnknownCommandIsBadInput) {
  EXPECT_EQ(Apverify("").exit_code, 2);
  EXPECT_EQ(Apverify("no-such-command").exit_code, 2);
  EXPECT_EQ(Apverify("model").exit_code, 2);
  const CommandResult version = Apverify("--version");
  EXPECT_EQ(version.exit_code, 0);
  EXPECT_THAT(version.out, HasSubstr("apverify"));
}

// model show --json describes the M545: 5 dofs, 10-14 t, and every joint with
// its name, type and (moving joints) limits and effort.
TEST_F(CliTest, ModelShowJson) {
  const CommandResult r = Apverify("model show --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = ParseJson(r);
  ASSERT_TRUE(j.is_object());
  EXPECT_EQ(j.at("dof"), 5);
  EXPECT_GE(j.at("total_mass").get<double>(), 10000);
  EXPECT_LE(j.at("total_mass").get<double>(), 14000);
  EXPECT_GT(j.at("moving_mass").get<double>(), 0);
  EXPECT_LT(j.at("moving_mass").get<double>(), j.at("total_mass").get<double>());
  ASSERT_TRUE(j.at("joints").is_array());
  int moving = 0;
  for (const json& joint : j.at("joints")) {
    ASSERT_TRUE(joint.contains("name")) << joint;
    ASSERT_TRUE(joint.contains("type")) << joint;
    if (joint.at("type") == "fixed") continue;
    ++moving;
    for (const char* key : {"lower", "upper", "effort"})
      ASSERT_TRUE(joint.contains(key)) << key << " missing in " << joint;
    EXPECT_LT(joint.at("lower").get<double>(), joint.at("upper").get<double>()) << joint;
    EXPECT_GT(joint.at("effort").get<double>(), 0) << joint;
  }
  EXPECT_EQ(moving, 5);
  // The text form names the robot and its dofs.
  const CommandResult text = Apverify("model show");
  EXPECT_EQ(text.exit_code, 0) << text.err;
  EXPECT_THAT(text.out, HasSubstr("m545"));
  EXPECT_THAT(text.out, HasSubstr("5 dof"));
  EXPECT_THAT(text.out, HasSubstr("telescope"));
}

// model check passes the shipped M545 (exit 0) and, on a copy with three
// errors, exits 2 and prints each of them with file:line.
TEST_F(CliTest, ModelCheckReportsEveryError) {
  const CommandResult ok = Apverify("model check '" + Shipped() + "'");
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_THAT(ok.out, HasSubstr("ok"));

  // A negative mass, a misspelt joint type and an unknown key.
  std::vector<std::string> lines;
  {
    std::istringstream in(ReadFile(Shipped()));
    std::string line;
    while (std::getline(in, line)) lines.push_back(line);
  }
  const auto edit = [&](const std::string& from, const std::vector<std::string>& to) {
    for (size_t i = 0; i < lines.size(); ++i) {
      if (lines[i] == from) {
        lines.erase(lines.begin() + i);
        lines.insert(lines.begin() + i, to.begin(), to.end());
        return;
      }
    }
    FAIL() << "the shipped m545.yaml has no line '" << from << "'";
  };
  edit("    mass: 4300", {"    mass: -4300"});
  edit("    type: revolute", {"    type: revolut"});
  edit("    upper: 1.28", {"    upper: 1.28", "    colour: red"});
  const auto line_of = [&](const std::string& text) {
    for (size_t i = 0; i < lines.size(); ++i)
      if (lines[i] == text) return static_cast<int>(i) + 1;
    return -1;
  };
  const fs::path broken = dir_ / "broken.yaml";
  {
    std::ofstream out(broken);
    for (const std::string& line : lines) out << line << "\n";
  }
  const CommandResult bad = Apverify("model check '" + broken.string() + "'");
  EXPECT_EQ(bad.exit_code, 2) << bad.out << bad.err;
  const std::string where = broken.string() + ":";
  for (const char* text : {"    mass: -4300", "    type: revolut", "    colour: red"}) {
    const int line = line_of(text);
    EXPECT_THAT(bad.err, HasSubstr(where + std::to_string(line) + ":"))
        << "no error at line " << line << " ('" << text << "'):\n" << bad.err;
  }
  EXPECT_THAT(bad.err, HasSubstr("-4300"));
  EXPECT_THAT(bad.err, HasSubstr("revolut"));
  EXPECT_THAT(bad.err, HasSubstr("colour"));
  // Every line is an "error: file:line:col: ..." message.
  std::istringstream err(bad.err);
  std::string line;
  int count = 0;
  while (std::getline(err, line)) {
    ++count;
    EXPECT_EQ(line.rfind("error: " + where, 0), 0u) << line;
  }
  EXPECT_GE(count, 3);
  // A file that does not exist is bad input too.
  const CommandResult missing = Apverify("model check '" + (dir_ / "missing.yaml").string() + "'");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_THAT(missing.err, HasSubstr("error:"));
}

// distance --json gives d_star, pair, p1, p2 and the pairs within d0, and the
// fast and exact tiers agree on d* within 1e-9 m at random configurations.
TEST_F(CliTest, DistanceJsonFastAndExactAgree) {
  const CommandResult show = Apverify("model show --json");
  ASSERT_EQ(show.exit_code, 0);
  std::vector<std::pair<double, double>> limits;
  const json model = ParseJson(show);
  for (const json& joint : model.at("joints"))
    if (joint.at("type") != "fixed") limits.emplace_back(joint.at("lower"), joint.at("upper"));
  const std::uint64_t seed = 31;
  std::mt19937_64 rng(seed);
  for (int k = 0; k < 6; ++k) {
    std::ostringstream q;
    q.precision(17);
    for (size_t i = 0; i < limits.size(); ++i) {
      q << (i ? "," : "")
        << std::uniform_real_distribution<double>(limits[i].first, limits[i].second)(rng);
    }
    const std::string what = "seed " + std::to_string(seed) + " q = " + q.str();
    json tier[2];
    const char* names[2] = {"fast", "exact"};
    for (int t = 0; t < 2; ++t) {
      const CommandResult r = Apverify("distance --q=" + q.str() + " --backend " + names[t] + " --json");
      ASSERT_EQ(r.exit_code, 0) << what << "\n" << r.err;
      tier[t] = ParseJson(r);
      const json& j = tier[t];
      ASSERT_TRUE(j.is_object()) << what;
      EXPECT_EQ(j.at("backend"), names[t]);
      const double d = j.at("d_star");
      EXPECT_GE(d, 0) << what;
      ASSERT_EQ(j.at("pair").size(), 2u) << what;
      ASSERT_EQ(j.at("p1").size(), 3u) << what;
      ASSERT_EQ(j.at("p2").size(), 3u) << what;
      double gap = 0;
      for (int c = 0; c < 3; ++c) {
        gap += std::pow(j.at("p1")[c].get<double>() - j.at("p2")[c].get<double>(), 2);
      }
      EXPECT_NEAR(std::sqrt(gap), d, 1e-9) << what;
      ASSERT_TRUE(j.at("pairs").is_array()) << what;
      for (const json& p : j.at("pairs")) {
        ASSERT_TRUE(p.contains("a") && p.contains("b") && p.contains("distance")) << p;
        EXPECT_GE(p.at("distance").get<double>(), d - 1e-12) << what;
        EXPECT_LE(p.at("distance").get<double>(), j.at("d0").get<double>()) << what;
      }
    }
    EXPECT_NEAR(tier[0].at("d_star").get<double>(), tier[1].at("d_star").get<double>(), 1e-9)
        << what;
    // The same pair, unless two pairs tie: then the exact tier lists the
    // fast tier's pair at d* too (when d* is within d0).
    if (tier[0].at("pair") != tier[1].at("pair")) {
      bool tie = false;
      for (const json& p : tier[1].at("pairs")) {
        tie |= json::array({p.at("a"), p.at("b")}) == tier[0].at("pair") &&
               std::abs(p.at("distance").get<double>() - tier[1].at("d_star").get<double>()) <=
                   1e-9;
      }
      EXPECT_TRUE(tie) << what << ": fast " << tier[0].at("pair") << ", exact "
                       << tier[1].at("pair");
    }
    EXPECT_TRUE(tier[1].contains("d_star_squared_exact")) << what;
  }
  // The text form prints d*.
  const CommandResult text = Apverify("distance --q 0,0.5,0,0,0");
  EXPECT_EQ(text.exit_code, 0) << text.err;
  EXPECT_THAT(text.out, HasSubstr("d* = "));
}

// A bad --q (wrong count, not a number, not finite) or backend exits 2 with an
// "error:" message on stderr.
TEST_F(CliTest, DistanceBadInputExitsTwo) {
  for (const char* args : {"--q 1,2,3", "--q 0,0,0,0,0,0", "--q 0,0,abc,0,0", "--q 0,x,0,0,0",
                           "--q 0,0,nan,0,0", "--q 0,0,inf,0,0",
                           "--q 0,0,0,0,0 --backend bogus", "--q 0,0,0,0,0 --d0 -1"}) {
    const CommandResult r = Apverify(std::string("distance ") + args);
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.out << r.err;
    EXPECT_THAT(r.err, HasSubstr("error:")) << args;
    EXPECT_TRUE(r.out.empty()) << args << ": " << r.out;
  }
  EXPECT_EQ(Apverify("distance").exit_code, 2);  // --q is required
}

// model pairs --sample 200 --json lists the collision pairs with the sampled
// minimum and maximum distance and a verdict; the plain listing works too.
TEST_F(CliTest, ModelPairsSampleJson) {
  const CommandResult r = Apverify("model pairs --sample 200 --seed 3 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = ParseJson(r);
  ASSERT_TRUE(j.is_object());
  EXPECT_EQ(j.at("samples"), 200);
  EXPECT_EQ(j.at("seed"), 3);
  ASSERT_TRUE(j.at("pairs").is_array());
  EXPECT_GT(j.at("pairs").size(), 0u);
  for (const json& p : j.at("pairs")) {
    for (const char* key : {"a", "b", "min_distance", "max_distance", "verdict"})
      ASSERT_TRUE(p.contains(key)) << key << " missing in " << p;
    EXPECT_GE(p.at("min_distance").get<double>(), 0) << p;
    EXPECT_LE(p.at("min_distance").get<double>(), p.at("max_distance").get<double>()) << p;
  }
  const CommandResult text = Apverify("model pairs");
  EXPECT_EQ(text.exit_code, 0) << text.err;
  EXPECT_THAT(text.out, HasSubstr(std::to_string(j.at("pairs").size()) + " collision pairs"));
  EXPECT_EQ(Apverify("model pairs --sample -5").exit_code, 2);
}

// simulate writes a trace and a summary with the documented keys; a bad
// scenario is bad input (exit 2) and leaves no output behind.
TEST_F(CliTest, SimulateWritesTraceAndSummary) {
  const fs::path scenario = dir_ / "short.yaml";
  std::ofstream(scenario) << "name: short\nduration: 0.5\ninitial:\n  q: [0, 0.5, -0.2, 0.3, -0.6]\n"
                             "controller:\n  type: joint_pd\n  kp: 200000\n  kd: 50000\n"
                             "  reference:\n    waypoints:\n      - {t: 0, q: [0, 0.5, -0.2, 0.3, -0.6]}\n"
                             "method:\n  name: ap+\n";
  const fs::path out = dir_ / "sim";
  const CommandResult r = Apverify("simulate '" + scenario.string() + "' --out '" + out.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(ReadFile(out / "summary.json"));
  for (const char* key : {"min_distance", "max_energy", "energy_bound", "collided", "saturated",
                          "final_tracking_error", "sim_time_s", "wall_time_s", "parameters",
                          "provenance"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_NEAR(j.at("sim_time_s").get<double>(), 0.5, 1e-9);
  const std::string csv = ReadFile(out / "trace.csv");
  EXPECT_THAT(csv, HasSubstr("t,q_cabin_turn"));
  EXPECT_GE(std::count(csv.begin(), csv.end(), '\n'), 50);

  std::ofstream(dir_ / "bad.yaml") << "name: bad\nduration: -1\n";
  const fs::path out2 = dir_ / "bad_out";
  const CommandResult bad =
      Apverify("simulate '" + (dir_ / "bad.yaml").string() + "' --out '" + out2.string() + "'");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(bad.err, HasSubstr("bad.yaml:2:"));
  EXPECT_THAT(bad.err, HasSubstr("duration"));
  EXPECT_FALSE(fs::exists(out2 / "summary.json"));
}

// experiment 3 writes the summary with both methods' metrics, the table and
// the figures.
TEST_F(CliTest, ExperimentWritesSummaryTableAndFigures) {
  const fs::path out = dir_ / "exp";
  const CommandResult r = Apverify("experiment 3 --out '" + out.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(ReadFile(out / "summary.json"));
  for (const char* method : {"ap", "ap+"})
    for (const char* key : {"min_distance", "max_energy", "collided", "max_tracking_error",
                            "final_tracking_error", "peak_deflection"})
      EXPECT_TRUE(j.at("exp3").at(method).contains(key)) << method << " " << key;
  EXPECT_TRUE(fs::exists(out / "table.md"));
  EXPECT_GT(fs::file_size(out / "fig5_exp3.png"), 1000u);
  EXPECT_GT(fs::file_size(out / "fig2_zones_exp3.png"), 1000u);
}



// apverify tune on a small static problem: exit 0, the fitted parameters
// within their bounds, metrics before and after, Ceres's summary, the
// falsification verdict; the fitted scenario is read by falsify; a bad config
// exits 2 naming the key.
TEST_F(CliTest, TuneSmallStaticProblem) {
  const std::string dir = APVERIFY_SCENARIO_DIR;
  const fs::path config = dir_ / "tune.yaml";
  std::ofstream(config) << "name: cli_tune\nseed: 2\nbase: " << dir
                        << "/exp2_narrow_passage.yaml\n"
                           "parameters:\n  E_A_trans: {lower: 3000, upper: 7000}\n"
                           "objectives: [{metric: position_access, target: 1.0}]\n"
                           "static: {samples: 200, voxel: 0.5}\n"
                           "plot: {points: 3}\n"
                           "falsify: {scenario: "
                        << dir << "/mutants/ap_plus_control.yaml, budget: 2}\n";
  const fs::path out = dir_ / "tune";
  const CommandResult t =
      Apverify("tune '" + config.string() + "' --no-plots --no-certify --json --out '" +
               out.string() + "'");
  ASSERT_EQ(t.exit_code, 0) << t.err;
  const json j = ParseJson(t);
  EXPECT_FALSE(j.contains("certification"));  // --no-certify
  const double fitted = j.at("tuned").at("E_A_trans").at("fitted").get<double>();
  EXPECT_GE(fitted, 3000.0);
  EXPECT_LE(fitted, 6600.0);  // E_A,max - gap
  EXPECT_GE(j.at("metrics_after").at("position_access").at("value").get<double>(),
            j.at("metrics_before").at("position_access").at("value").get<double>());
  EXPECT_TRUE(j.at("falsification").at("held").get<bool>());
  EXPECT_EQ(j.at("falsification").at("simulations").get<long>(), 2);
  EXPECT_EQ(j.at("sweep").at("points").size(), 3u);
  for (const char* key : {"seed", "provenance", "ceres", "fitted_parameters"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_THAT(ReadFile(out / "ceres_summary.txt"), HasSubstr("Termination"));
  const CommandResult f = Apverify("falsify '" + (out / "fitted_falsify.yaml").string() +
                                   "' --budget 1 --duration 0.5 --out '" +
                                   (dir_ / "fal").string() + "' --json");
  EXPECT_EQ(f.exit_code, 0) << f.err;

  std::ofstream(dir_ / "bad.yaml") << "base: " << dir << "/exp2_narrow_passage.yaml\n"
                                   << "parameters: {E_A_max: {lower: 9000, upper: 8000}}\n";
  const CommandResult bad = Apverify("tune '" + (dir_ / "bad.yaml").string() + "'");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(bad.err, HasSubstr("bad.yaml:2:"));
  EXPECT_THAT(bad.err, HasSubstr("parameters.E_A_max.upper = 8000; must be > lower (9000)"));
  EXPECT_THAT(bad.err, HasSubstr("objectives"));
}

}  // namespace
}  // namespace apverify::verifier
