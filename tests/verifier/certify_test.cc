// End-to-end tests of `apverify certify` and `apverify check` on the built-in
// M545: verdicts and exit codes on the default AP+ config and on a mutant,
// the evidence files, and the report rendered in headless Chromium.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/support/chromium.h"
#include "tests/support/run_command.h"

namespace apverify::verifier {
namespace {

using nlohmann::json;
using test::ReadFile;
using ::testing::HasSubstr;
using ::testing::Not;
namespace fs = std::filesystem;

const std::string kQuick = std::string(APVERIFY_TEST_DATA_DIR) + "/certify/quick.yaml";
const std::string kSelfCheck = std::string(APVERIFY_TEST_DATA_DIR) + "/certify/self_check.yaml";
const std::string kDefault = std::string(APVERIFY_SCENARIO_DIR) + "/certify/m545_ap_plus.yaml";
const std::string kMutant =
    std::string(APVERIFY_SCENARIO_DIR) + "/certify/m545_mutant_energy_ceiling.yaml";

class CertifyTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("apverify_certify_test_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ignored;
    if (!HasFailure()) fs::remove_all(dir_, ignored);
  }
  test::CommandResult Apverify(const std::string& args) const {
    return test::RunCommand(std::string("'") + APVERIFY_BIN + "' " + args,
                            (dir_ / "stderr.txt").string());
  }
  static json Json(const fs::path& p) { return json::parse(ReadFile(p.string())); }
  // No temporary file of an atomic write is left behind.
  static void ExpectNoTemporaries(const fs::path& dir) {
    for (const auto& e : fs::recursive_directory_iterator(dir))
      EXPECT_THAT(e.path().filename().string(), Not(HasSubstr(".tmp"))) << e.path();
  }
  fs::path dir_;
};

TEST_F(CertifyTest, QuickConfigPassesWithCompleteEvidence) {
  const fs::path out = dir_ / "out";
  const auto r = Apverify("certify '" + kQuick + "' --out '" + out.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_THAT(r.out, HasSubstr("verdict: PASS"));
  // Progress is logged even when stderr is not a terminal.
  EXPECT_THAT(r.err, HasSubstr("certify: falsification 1/1"));

  const json e = Json(out / "evidence.json");
  EXPECT_EQ(e["verdict"], "pass");
  EXPECT_EQ(e["seed"], 7);
  EXPECT_EQ(e["config"]["hash"].get<std::string>().size(), 16u);
  EXPECT_FALSE(e["provenance"]["version"].get<std::string>().empty());
  EXPECT_FALSE(e["provenance"]["git_commit"].get<std::string>().empty());
  EXPECT_EQ(e["parameters"]["E_A_max"], 6800.0);
  // The sampled-data precondition: the model's quantities enclosed over the
  // joint box before the runs (each verified bound at least its largest
  // sample), the bound at the one rate every run uses, and its claim.
  const json& sd = e["sampled_data_precondition"];
  ASSERT_TRUE(sd["computed"]) << sd;
  EXPECT_TRUE(sd["gates_verdict"]);
  const json& enc = sd["enclosure"];
  ASSERT_TRUE(enc["computed"]) << enc;
  EXPECT_EQ(enc["open_boxes"], 0);
  EXPECT_GT(enc["boxes"].get<long>(), 1000);
  ASSERT_GT(enc["quantities"].size(), 4u);
  for (const json& q : enc["quantities"])
    EXPECT_GE(q["verified_bound"].get<double>(), q["largest_sample"].get<double>()) << q;
  ASSERT_EQ(sd["rates"].size(), 1u) << sd["rates"];
  const json& at = sd["rates"][0];
  EXPECT_EQ(at["rate"], 1000.0);
  EXPECT_EQ(at["passes"].get<bool>(), at["peak"].get<double>() < sd["V_c_hat"].get<double>());
  // Table 1 at 1 kHz passes it (docs/sampled_data.md).
  EXPECT_TRUE(at["passes"]) << at;
  EXPECT_LT(at["min_rate"].get<double>(), 1000.0);
  bool experiment = false;
  for (const json& u : at["used_by"]) experiment = experiment || u == "experiment exp1 ap+";
  EXPECT_TRUE(experiment) << at["used_by"];
  bool claimed = false;
  for (const json& c : e["claims"])
    if (c["id"] == "sampled_data_precondition") {
      claimed = true;
      EXPECT_EQ(c["label"], "proved under") << c;
      EXPECT_TRUE(c["holds"]) << c;
    }
  EXPECT_TRUE(claimed) << e["claims"];
  EXPECT_TRUE(e["parameter_warnings"].empty()) << e["parameter_warnings"];
  EXPECT_THAT(r.err, HasSubstr("sampled-data precondition at "));
  // 1 scenario, 3 experiments x 2 methods, 1 worst falsification input.
  ASSERT_EQ(e["runs"].size(), 8u);
  for (const json& run : e["runs"]) {
    ASSERT_EQ(run["invariants"].size(), 7u) << run["name"];
    EXPECT_TRUE(run["exact_distance"]["evaluated"]) << run["name"];
    if (run["counts_for_verdict"]) {
      for (const json& i : run["invariants"]) EXPECT_NE(i["verdict"], "fail") << run["name"] << i;
      EXPECT_EQ(run["exact_distance"]["verdict"], "pass") << run["name"];
    }
  }
  // 50 and 1000 Hz, and the self-check of the slowest clean rate (50 Hz:
  // two runs of two simulations find nothing there either).
  ASSERT_EQ(e["rate_sweep"]["rates"].size(), 3u);
  EXPECT_TRUE(e["rate_sweep"]["rates"][1]["self_check"]) << e["rate_sweep"]["rates"][1];
  EXPECT_EQ(e["rate_sweep"]["rates"][1]["control_rate"], 50);
  EXPECT_EQ(e["rate_sweep"]["rates"][1]["runs_planned"], 2);
  EXPECT_EQ(e["falsification"][0]["uniform_samples"], 4);
  EXPECT_LT(e["falsification"][0]["violation_probability_upper_95"].get<double>(), 1.0);

  const std::string junit = ReadFile((out / "junit.xml").string());
  EXPECT_THAT(junit, HasSubstr("<testsuites name=\"apverify certify quick_ap_plus\""));
  EXPECT_THAT(junit, HasSubstr("failures=\"0\""));
  EXPECT_THAT(junit, HasSubstr("name=\"energy_bound\""));
  EXPECT_THAT(junit, HasSubstr("name=\"dissipation\""));
  // 1 precondition + 8 runs x 9 cases (7 invariants, the exact distance, the
  // continuous-time distance bound) + 1 falsification run
  // + 3 control rates (the self-check's included) + 8 claims (the
  // sampled-data precondition, the 5 deciding runs' distance bounds, the
  // falsification's, the rate boundary's).
  EXPECT_THAT(junit, HasSubstr("tests=\"85\""));
  EXPECT_THAT(junit, HasSubstr("name=\"rate_50Hz_self_check\""));
  EXPECT_THAT(junit, HasSubstr("<system-out>proved under S1 (checked), S3 (checked), S4 "
                               "(assumed): AP+ keeps E_A &lt; V_c_hat = 8000 J"));
  // The bound of every run: positive, and said so in its words, in both files.
  for (const json& run : e["runs"]) {
    const json& b = run["distance_bound"];
    EXPECT_EQ(b["status"], "positive") << run["name"];
    EXPECT_GT(b["bound"].get<double>(), 0) << run["name"];
    EXPECT_LE(b["bound"].get<double>(), b["sampled_min_distance"].get<double>()) << run["name"];
    EXPECT_THAT(b["claim"].get<std::string>(), HasSubstr("(continuous-time bound")) << run["name"];
  }
  EXPECT_THAT(junit, HasSubstr("name=\"continuous_distance_bound\""));
  EXPECT_THAT(junit, HasSubstr("<system-out>d* &gt;= "));
  EXPECT_THAT(junit, HasSubstr("(continuous-time bound; sampled minimum"));
  EXPECT_THAT(junit, HasSubstr("name=\"rate_50Hz\""));
  // What the rate search showed, in its own words, in every output.
  for (const json& r : e["rate_sweep"]["rates"])
    EXPECT_THAT(r["claim"].get<std::string>(),
                HasSubstr(r["falsified"] ? "violation found at " : "no violation found at "));
  EXPECT_THAT(e["rate_sweep"]["boundary"].get<std::string>(), Not(HasSubstr("safe rate")));

  const std::string html = ReadFile((out / "report.html").string());
  EXPECT_THAT(html, HasSubstr("data-verdict=\"pass\""));
  EXPECT_THAT(html, Not(HasSubstr("http://")));  // self-contained: nothing to fetch
  EXPECT_THAT(html, Not(HasSubstr("https://")));
  EXPECT_THAT(html, Not(HasSubstr("is missing")));
  // The precondition's quantities as [largest sample, verified bound] and the
  // proved threshold beside the search boundary, labelled by what it rests on.
  EXPECT_THAT(html, HasSubstr("<th>largest sample</th><th>verified bound</th>"));
  EXPECT_THAT(html, HasSubstr("By analysis (proved under S1 (checked), S3 (checked), S4 "));
  EXPECT_THAT(html, HasSubstr("for every nominal command in the actuator box and every start in "
                              "the safe set at control rates &gt;= "));
  EXPECT_EQ(std::count(html.begin(), html.end(), '\n') > 50, true);
  ExpectNoTemporaries(out);

  // The report in a real browser, 1400 px wide: it loads, shows the
  // verdict, every embedded figure decodes and every table fits the window
  // (no table runs past it or scrolls in its box). The screenshot is kept in
  // the build tree.
  if (!test::ChromiumAvailable()) GTEST_SKIP() << "chromium (Debian package chromium) is missing";
  const fs::path shots = fs::path(APVERIFY_TEST_OUTPUT_DIR);
  fs::create_directories(shots);
  const std::string page = fs::absolute(out / "report.html").string();
  const auto dom = test::ChromiumDom(page, (dir_ / "chromium_dom.txt").string());
  ASSERT_EQ(dom.exit_code, 0) << "chromium (Debian package chromium) failed:\n" << dom.err;
  EXPECT_THAT(dom.out, HasSubstr("data-verdict=\"pass\""));
  EXPECT_THAT(dom.out, HasSubstr("Verdict: <strong>PASS</strong>"));
  int loaded = 0, images = 0, wide = 0, tables = 0;
  ASSERT_TRUE(test::PageCounts(dom.out, "data-images-loaded", &loaded, &images))
      << "the page's load handler did not run";
  EXPECT_EQ(loaded, images) << "figures that did not decode";
  EXPECT_GE(images, 7);  // the certified zones + 2 per experiment
  ASSERT_TRUE(test::PageCounts(dom.out, "data-wide-tables", &wide, &tables));
  EXPECT_EQ(wide, 0) << "tables wider than a 1400 px window, of " << tables;
  EXPECT_GE(tables, 7);
  EXPECT_THAT(dom.err, Not(HasSubstr("Uncaught")));
  EXPECT_THAT(dom.err, Not(HasSubstr("net::ERR_")));
  const fs::path shot = shots / "report_screenshot.png";
  const auto s = test::ChromiumScreenshot(page, shot.string(), (dir_ / "chromium_shot.txt").string());
  ASSERT_EQ(s.exit_code, 0) << s.err;
  EXPECT_GT(fs::file_size(shot), 50000u) << shot;
  std::printf("report screenshot: %s\n", shot.c_str());
}

TEST_F(CertifyTest, MutantConfigFailsWithReplayableCounterexample) {
  const fs::path out = dir_ / "out";
  const auto r = Apverify("certify '" + kMutant + "' --no-plots --out '" + out.string() + "'");
  ASSERT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_THAT(r.out, HasSubstr("verdict: FAIL"));
  EXPECT_THAT(r.out, HasSubstr("E_A_max = 9000"));
  const json e = Json(out / "evidence.json");
  EXPECT_EQ(e["verdict"], "fail");
  ASSERT_EQ(e["falsification"].size(), 1u);
  const json& f = e["falsification"][0];
  EXPECT_TRUE(f["falsified"]);
  EXPECT_EQ(f["classification"], "precondition");  // E_A_max = 9000 J >= V_c_hat
  const std::string junit = ReadFile((out / "junit.xml").string());
  EXPECT_THAT(junit, HasSubstr("<failure message="));
  EXPECT_THAT(ReadFile((out / "report.html").string()), HasSubstr("data-verdict=\"fail\""));
  // The counterexample replays (with the config's parameters, not the
  // scenario file's) and the exact tier confirms the contact.
  const fs::path cx = out / f["counterexample"].get<std::string>();
  ASSERT_TRUE(fs::exists(cx)) << cx;
  const auto rep = Apverify("replay '" + cx.string() + "' --json");
  ASSERT_EQ(rep.exit_code, 0) << rep.out << rep.err;
  const json j = json::parse(rep.out);
  EXPECT_TRUE(j["reproduced"]);
  EXPECT_LE(j["robustness"].get<double>(), 0.0);
  EXPECT_LE(j["exact_min_distance"].get<double>(), 1e-9);
}

// A deliberately weak rate search (1 run of 3 simulations per rate) misses
// the violations at 50 Hz; the self-check (fresh seeds, twice the probes'
// runs) finds them and the boundary moves, said so in the claim. Every
// counterexample certify leaves in its folder (here one per violated rate)
// replays as reproduced: each was replayed before it was written.
TEST_F(CertifyTest, SelfCheckCorrectsAWeakFirstSearchAndEveryCounterexampleReplays) {
  const fs::path out = dir_ / "out";
  const auto r = Apverify("certify '" + kSelfCheck + "' --no-plots --out '" + out.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const json e = Json(out / "evidence.json");
  const json& rates = e["rate_sweep"]["rates"];
  bool swept_clean = false, corrected = false;
  for (const json& x : rates) {
    if (x["control_rate"] == 50 && !x["self_check"].get<bool>())
      swept_clean = !x["falsified"].get<bool>();
    if (x["control_rate"] == 50 && x["self_check"].get<bool>())
      corrected = x["falsified"].get<bool>();
  }
  EXPECT_TRUE(swept_clean) << "the weak first search finds nothing at 50 Hz: " << rates;
  EXPECT_TRUE(corrected) << "the self-check finds a violation there: " << rates;
  EXPECT_GT(e["rate_sweep"]["fastest_falsified_rate"].get<double>(), 50) << "the boundary moved";
  EXPECT_THAT(e["rate_sweep"]["boundary"].get<std::string>(),
              HasSubstr("the self-check found violations the first search missed at 50 Hz"));
  // Every counterexample file under the folder, through `apverify replay`.
  int files = 0;
  for (const auto& f : fs::directory_iterator(out / "counterexamples")) {
    if (f.path().extension() != ".json") continue;
    ++files;
    const auto rep = Apverify("replay '" + f.path().string() + "' --json");
    EXPECT_EQ(rep.exit_code, 0) << f.path() << rep.out << rep.err;
    if (rep.exit_code != 0) continue;
    const json j = json::parse(rep.out);
    EXPECT_EQ(j["status"], "reproduced") << f.path() << j.dump(1);
  }
  EXPECT_GE(files, 2) << "a config that finds several";
  // One of them with an input hash deleted: refused (exit 2, naming the
  // field), not replayed without that stale check.
  std::string named;
  for (const json& x : rates)
    if (named.empty()) named = x["counterexample"].get<std::string>();
  ASSERT_FALSE(named.empty()) << rates;
  json cx = Json(out / named);
  cx["inputs"].erase("robot_hash");
  const fs::path edited = out / "counterexamples" / "edited.json";
  std::ofstream(edited) << cx.dump(1);
  const auto rep = Apverify("replay '" + edited.string() + "'");
  EXPECT_EQ(rep.exit_code, 2) << rep.out << rep.err;
  EXPECT_THAT(rep.err, HasSubstr("key inputs.robot_hash is missing"));
  fs::remove(edited);
  // Each one the evidence names exists.
  for (const json& x : rates)
    if (!x["counterexample"].get<std::string>().empty()) {
      EXPECT_TRUE(fs::exists(out / x["counterexample"].get<std::string>())) << x;
    }
}

// `apverify precondition`: the default config's bound at its 1 kHz, term by
// term (they add up to the peak's excess over E_A,max), the free power P
// behind the largest, the smallest passing rate, the sensitivities; the
// near-ceiling parameters fail it (exit 1); a rate of 0 is bad input.
TEST_F(CertifyTest, PreconditionModeBreaksThePeakDown) {
  const auto r = Apverify("precondition --json");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const json j = json::parse(r.out);
  EXPECT_TRUE(j["maxima"]["verified"]);
  ASSERT_EQ(j["rates"].size(), 1u);
  const json& at = j["rates"][0];
  EXPECT_EQ(at["rate_Hz"], 1000);
  EXPECT_TRUE(at["passes"]);
  double sum = 0;
  for (const json& t : at["terms"]) sum += t["value_J"].get<double>();
  EXPECT_NEAR(sum, at["peak_J"].get<double>() - j["E_A_max_J"].get<double>(),
              1e-6 * at["peak_J"].get<double>());
  EXPECT_EQ(at["dominant_quantity"], "P");
  EXPECT_GT(at["min_rate_Hz"].get<double>(), 900);
  EXPECT_LT(at["min_rate_Hz"].get<double>(), 1000);
  EXPECT_EQ(at["sensitivities"][0]["parameter"], "E_A_trans");
  EXPECT_LT(j["seconds"].get<double>(), 60) << "the enclosure is cached after the first run";
  const auto text = Apverify("precondition");
  EXPECT_EQ(text.exit_code, 0) << text.err;
  EXPECT_THAT(text.out, HasSubstr("the largest term rests on P"));
  EXPECT_THAT(text.out, HasSubstr("B2: the free power P over the period"));
  const auto near = Apverify("precondition '" + std::string(APVERIFY_TEST_DATA_DIR) +
                             "/certify/near_ceiling.yaml'");
  EXPECT_EQ(near.exit_code, 1) << near.out << near.err;
  EXPECT_THAT(near.out, HasSubstr("FAILS at a rate"));
  const auto bad = Apverify("precondition --rate 0");
  EXPECT_EQ(bad.exit_code, 2) << bad.out << bad.err;
}

TEST_F(CertifyTest, CheckGatesTheDefaultAndTheMutant) {
  const fs::path bad = dir_ / "bad";
  // What an earlier run left there must not survive as if this run wrote it.
  fs::create_directories(bad / "counterexamples");
  std::ofstream(bad / "counterexamples" / "stale.json") << "{}";
  std::ofstream(bad / "evidence.json") << "{\"verdict\": \"pass\"}";
  // A certify's report saying PASS beside check's failing evidence was stale.
  std::ofstream(bad / "report.html") << "<p>verdict: PASS</p>";
  fs::create_directories(bad / "figures");
  std::ofstream(bad / "figures" / "fig2_zones.png") << "old";
  const auto m = Apverify("check '" + kMutant + "' --out '" + bad.string() + "' --junit '" +
                          (dir_ / "mutant.xml").string() + "'");
  ASSERT_EQ(m.exit_code, 1) << m.out << m.err;
  EXPECT_THAT(m.out, HasSubstr("replay: apverify replay "));
  EXPECT_THAT(ReadFile((dir_ / "mutant.xml").string()), HasSubstr("<failure"));
  EXPECT_FALSE(fs::exists(bad / "counterexamples" / "stale.json"));
  EXPECT_FALSE(fs::exists(bad / "report.html"));
  EXPECT_FALSE(fs::exists(bad / "figures"));
  EXPECT_EQ(Json(bad / "evidence.json")["verdict"], "fail");

  const fs::path good = dir_ / "good";
  const auto g = Apverify("check --out '" + good.string() + "'");
  ASSERT_EQ(g.exit_code, 0) << g.out << g.err;
  EXPECT_THAT(g.out, HasSubstr("verdict: PASS"));
  const std::string junit = ReadFile((good / "junit.xml").string());
  EXPECT_THAT(junit, HasSubstr("failures=\"0\""));
  // What the gate did not run is said, in its output, JUnit and evidence.
  EXPECT_THAT(g.out, HasSubstr("not run by check: experiments"));
  EXPECT_THAT(g.out, HasSubstr("not run by check: control-rate search"));
  EXPECT_THAT(junit, HasSubstr("<testsuite name=\"apverify.not_run\" tests=\"2\" failures=\"0\" "
                               "skipped=\"2\">"));
  const json e = Json(good / "evidence.json");
  EXPECT_EQ(e["not_run"].size(), 2u);
  EXPECT_EQ(e["config"]["file"], kDefault);
  // The overspeed scenario starts above E_A,max: dissipation and limiting
  // were checked on real ticks, not vacuously.
  bool exercised = false;
  for (const json& run : e["runs"])
    for (const json& i : run["invariants"])
      if (i["id"] == "dissipation" && i["ticks_checked"].get<long>() > 10) exercised = true;
  EXPECT_TRUE(exercised);
  ExpectNoTemporaries(good);
}

// E_A,max within 200 J of V_c_hat at 1 kHz (issue 17 item 4): the
// sampled-data precondition flags it before the first simulation and fails
// the verdict; the benchmark's search falsifies it at that rate (E_A past
// V_c_hat; class precondition, the bound failing there too), so the flag is
// not the bound's looseness alone.
TEST_F(CertifyTest, NearCeilingParametersFailTheSampledDataPreconditionAndAreFalsified) {
  const std::string data = APVERIFY_TEST_DATA_DIR;
  const fs::path out = dir_ / "near";
  const auto r = Apverify("certify '" + data + "/certify/near_ceiling.yaml' --no-plots --out '" +
                          out.string() + "'");
  ASSERT_EQ(r.exit_code, 1) << r.out << r.err;
  const size_t flag = r.err.find("UNSAFE: sampled-data precondition at 1000 Hz");
  ASSERT_NE(flag, std::string::npos) << r.err;
  EXPECT_LT(flag, r.err.find("scenario 1/1")) << "flagged before any simulation";
  const json e = Json(out / "evidence.json");
  EXPECT_EQ(e["verdict"], "fail");
  const json& at = e["sampled_data_precondition"]["rates"][0];
  EXPECT_EQ(at["rate"], 1000.0);
  EXPECT_FALSE(at["passes"]);
  EXPECT_GE(at["peak"].get<double>(), 8000.0);
  EXPECT_GT(at["min_rate"].get<double>(), 1000.0);
  bool reason = false;
  for (const json& line : e["reasons"])
    reason = reason ||
             line.get<std::string>().find("sampled-data precondition at 1000 Hz (used by") == 0;
  EXPECT_TRUE(reason) << e["reasons"];

  const auto f = Apverify(
      "falsify '" + data + "/sampled_data/near_ceiling.yaml' --optimizer neldermead "
      "--init-samples 1 --restart-after 10 --initial-step 1.0 --box-margin 0.5 "
      "--coarse-restarts 2 --saturation-weight 0.05 --control-points 3 --interpolation linear "
      "--effort-fraction 0.5 --plant fast --budget 100 --seed 7 --out '" +
      (dir_ / "near_falsify").string() + "'");
  ASSERT_EQ(f.exit_code, 1) << f.out << f.err;
  const json res = Json(dir_ / "near_falsify" / "result.json");
  EXPECT_TRUE(res["falsified"]);
  // falsify judges the same bound: at 1 kHz it fails for these parameters,
  // so the violation is outside the guarantee's premises, as certify says.
  EXPECT_EQ(res["classification"], "precondition");
  EXPECT_GT(res["max_energy"].get<double>(), 8000.0);
}

TEST_F(CertifyTest, BadConfigIsRejectedWithEveryProblemAndNoOutput) {
  const fs::path cfg = dir_ / "bad.yaml";
  std::ofstream(cfg) << "name: bad\nmethod: {name: ap+, E_A_trans: 7000, E_A_max: 6000}\n"
                        "scenarios: [missing.yaml]\nfalsification:\n  scenarios: []\n"
                        "  optimizers: [simplex]\n  budget: 0\n"
                        "rate_sweep: {rates: [100, 50], runs: 0, probe_runs: 65}\n"
                        "colour: red\n";
  const fs::path out = dir_ / "out";
  const auto r = Apverify("certify '" + cfg.string() + "' --out '" + out.string() + "'");
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  const std::string f = cfg.string();
  EXPECT_THAT(r.err, HasSubstr(f + ":2:"));                     // the method's rule
  EXPECT_THAT(r.err, HasSubstr("method.E_A_max = 6000; violates 0 < E_A_trans < E_A_max"));
  EXPECT_THAT(r.err, HasSubstr(f + ":3:"));
  EXPECT_THAT(r.err, HasSubstr("scenarios[0] = missing.yaml; no such file"));
  EXPECT_THAT(r.err, HasSubstr("falsification.scenarios"));
  EXPECT_THAT(r.err, HasSubstr("falsification.optimizers[0] = simplex; must be one of"));
  EXPECT_THAT(r.err, HasSubstr("falsification.budget = 0; must be >= 1"));
  EXPECT_THAT(r.err, HasSubstr("rate_sweep.rates[1] = 50; rates must be strictly ascending"));
  EXPECT_THAT(r.err, HasSubstr("rate_sweep.runs = 0; must be an integer >= 1"));
  EXPECT_THAT(r.err, HasSubstr("rate_sweep.probe_runs = 65; must be an integer >= 1 and <= 64"));
  EXPECT_THAT(r.err, HasSubstr("colour"));
  EXPECT_FALSE(fs::exists(out)) << "nothing is written for bad input";
}

}  // namespace
}  // namespace apverify::verifier
