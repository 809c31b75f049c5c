// End to end: `apverify tune` on a small copy of the shipped M545 config
// (tests/data/tune/quick.yaml) writes report.html next to tune.json; the
// report renders in headless Chromium 1400 px wide with every figure
// decoded and every table within the window, the trade-off has five
// margins, each with its fit, metrics and falsification, and the chosen
// point's certification (a small config) is run and its verdict linked.
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/support/chromium.h"
#include "tests/support/run_command.h"

namespace apverify::verifier {
namespace {

using nlohmann::json;
using ::testing::HasSubstr;
using ::testing::Not;
namespace fs = std::filesystem;

TEST(TuneReportTest, QuickConfigReportRendersWithTheTradeoff) {
  const fs::path dir = fs::temp_directory_path() /
                       ("apverify_tune_report_test_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path out = dir / "out";
  const std::string config = std::string(APVERIFY_TEST_DATA_DIR) + "/tune/quick.yaml";
  const std::string certify = std::string(APVERIFY_TEST_DATA_DIR) + "/certify/quick.yaml";
  const auto r = test::RunCommand(std::string("'") + APVERIFY_BIN + "' tune '" + config +
                                      "' --out '" + out.string() + "' --certify-config '" +
                                      certify + "'",
                                  (dir / "stderr.txt").string());
  // The fitted parameters hold the falsification; the chosen point's
  // certification decides the rest of the exit status (on this small config
  // its falsification saturates the actuators: FAIL, exit 1).
  const json cert = json::parse(test::ReadFile((out / "certify/evidence.json").string()));
  const std::string verdict = cert.at("verdict");
  ASSERT_EQ(r.exit_code, verdict == "pass" ? 0 : 1) << r.out << r.err;
  EXPECT_THAT(r.out, HasSubstr("trade-off (5 fits"));
  EXPECT_THAT(r.out, HasSubstr(std::string("certification of the chosen point: ") +
                               (verdict == "pass" ? "PASS" : "FAIL")));
  const json j = json::parse(test::ReadFile((out / "tune.json").string()));
  EXPECT_TRUE(j.at("falsification").at("held").get<bool>());
  const json& points = j.at("tradeoff").at("points");
  ASSERT_EQ(points.size(), 5u);
  double last_margin = INFINITY;
  int chosen = 0;
  for (const json& p : points) {
    const double margin = p.at("energy_margin").get<double>();
    EXPECT_LT(margin, last_margin);  // from large to small
    last_margin = margin;
    chosen += p.at("chosen").get<bool>() ? 1 : 0;
    EXPECT_TRUE(p.at("converged").get<bool>()) << margin;
    EXPECT_TRUE(p.at("metrics").at("position_access").at("value").is_number()) << margin;
    EXPECT_TRUE(p.at("metrics").at("dynamic_reach").at("value").is_number()) << margin;
    EXPECT_GE(p.at("falsification").at("simulations").get<long>(), 1) << margin;
    EXPECT_TRUE(p.at("falsification").at("best_robustness").is_number()) << margin;
    EXPECT_EQ(p.at("rates").size(), 2u) << margin;  // 10 Hz and the scenario's 1000 Hz
    // Every fit under the sampled-data precondition at 1 kHz: its peak at
    // least 1 % of V_c_hat (80 J) below V_c_hat (issue 36).
    EXPECT_GE(p.at("precondition_margin_J").get<double>(), 80 - 1e-6) << margin;
  }
  EXPECT_EQ(chosen, 1);
  EXPECT_EQ(j.at("sensitivities").at("jacobian_d_residual_d_fraction").size(), 5u);  // 2 + 3 priors
  EXPECT_EQ(j.at("outputs").at("report"), out.string() + "/report.html");
  // The chosen point certified: its own evidence, whose verdict tune.json
  // and the page repeat, and whose parameters are the fitted ones.
  EXPECT_EQ(j.at("certification").at("verdict"), cert.at("verdict"));
  EXPECT_EQ(cert.at("parameters").at("E_A_max"), j.at("fitted_parameters").at("E_A_max"));
  EXPECT_TRUE(fs::exists(out / "certify/report.html"));

  const std::string html = test::ReadFile((out / "report.html").string());
  EXPECT_THAT(html, HasSubstr(std::string("data-verdict=\"") + (verdict == "pass" ? "pass" : "fail")));
  EXPECT_THAT(html, HasSubstr("data-certify-verdict=\"" + cert.at("verdict").get<std::string>()));
  EXPECT_THAT(html, HasSubstr("<a href=\"certify/report.html\">"));
  EXPECT_THAT(html, Not(HasSubstr("http://")));  // self-contained
  EXPECT_THAT(html, Not(HasSubstr("https://")));
  EXPECT_THAT(html, Not(HasSubstr("is missing")));
  for (const char* id : {"id=\"parameter-table\"", "id=\"preconditions\"", "id=\"metrics-table\"",
                         "id=\"sensitivities\"", "id=\"tradeoff-table\"",
                         "id=\"falsification-table\"", "id=\"provenance-table\""})
    EXPECT_THAT(html, HasSubstr(id));

  if (!test::ChromiumAvailable()) GTEST_SKIP() << "chromium (Debian package chromium) is missing";
  const std::string page = fs::absolute(out / "report.html").string();
  const auto dom = test::ChromiumDom(page, (dir / "chromium_dom.txt").string());
  ASSERT_EQ(dom.exit_code, 0) << "chromium failed:\n" << dom.err;
  int loaded = 0, images = 0, wide = 0, tables = 0;
  ASSERT_TRUE(test::PageCounts(dom.out, "data-images-loaded", &loaded, &images))
      << "the page's load handler did not run";
  EXPECT_EQ(loaded, images) << "figures that did not decode";
  EXPECT_EQ(images, 4);  // reach map, speed budget, sweep, trade-off
  ASSERT_TRUE(test::PageCounts(dom.out, "data-wide-tables", &wide, &tables));
  EXPECT_EQ(wide, 0) << "tables wider than a 1400 px window, of " << tables;
  EXPECT_THAT(dom.err, Not(HasSubstr("Uncaught")));
  EXPECT_THAT(dom.err, Not(HasSubstr("net::ERR_")));
  if (!HasFailure()) fs::remove_all(dir);
}

}  // namespace
}  // namespace apverify::verifier
