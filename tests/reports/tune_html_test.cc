// The tune report's pieces on hand-made data: the reach map's projection of
// voxels onto a view, and report.html's tables (the parameters with their
// limits, the sensitivities, the trade-off with the chosen point and the
// violated point marked) on the shared page skeleton.
#include <filesystem>
#include <regex>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "analysis/tuning/tune_config.h"
#include "reports/provenance.h"
#include "reports/tune_figures.h"
#include "reports/tune_outputs.h"

namespace apverify::reports {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

// Four voxels of 1 m: two share the side view's column (x, z) = (0.5, 0.5),
// one of them reachable only after the fit; one column is reachable with
// both parameter sets, one with neither.
TEST(ReachMapTest, ProjectionHandComputed) {
  const std::vector<Eigen::Vector3d> centers = {
      {0.5, 0.5, 0.5}, {0.5, 1.5, 0.5}, {1.5, 0.5, -0.5}, {-0.5, 2.5, 0.5}};
  const std::vector<bool> before = {true, false, true, false};
  const std::vector<bool> after = {true, true, true, false};
  const std::vector<ReachColumn> side = ProjectReach(centers, 1.0, before, after, 0, 2);
  ASSERT_EQ(side.size(), 3u);  // ordered by (x, z)
  EXPECT_DOUBLE_EQ(side[0].a, -0.5);
  EXPECT_EQ(side[0].Cell(false), ReachCell::kRestricted);
  EXPECT_EQ(side[0].Cell(true), ReachCell::kRestricted);
  EXPECT_DOUBLE_EQ(side[1].a, 0.5);
  EXPECT_DOUBLE_EQ(side[1].b, 0.5);
  EXPECT_EQ(side[1].voxels, 2);
  EXPECT_EQ(side[1].reachable_before, 1);
  EXPECT_EQ(side[1].gained, 1);
  EXPECT_EQ(side[1].Cell(false), ReachCell::kRestricted);
  EXPECT_EQ(side[1].Cell(true), ReachCell::kGained);
  EXPECT_DOUBLE_EQ(side[2].b, -0.5);
  EXPECT_EQ(side[2].Cell(false), ReachCell::kReachable);
  EXPECT_EQ(side[2].Cell(true), ReachCell::kReachable);
  // From above (x, y) every voxel has its own column; one is lost.
  const std::vector<bool> lost = {false, false, true, false};
  const std::vector<ReachColumn> top = ProjectReach(centers, 1.0, before, lost, 0, 1);
  ASSERT_EQ(top.size(), 4u);
  int n_lost = 0;
  for (const ReachColumn& c : top) n_lost += c.Cell(true) == ReachCell::kLost ? 1 : 0;
  EXPECT_EQ(n_lost, 1);
}

analysis::TradeoffPoint Point(double margin, bool chosen, bool falsified, double reach) {
  analysis::TradeoffPoint p;
  p.margin = {margin, chosen ? analysis::MarginSource::kChosen : analysis::MarginSource::kConfig};
  p.fit.usable = p.fit.converged = true;
  p.fit.fitted.E_A_max = 8000 - margin;
  p.fit.fitted.E_A_trans = 7800 - margin;
  p.metrics.hard[static_cast<int>(analysis::Metric::kPositionAccess)] = reach;
  p.falsification.falsified = falsified;
  p.falsification.best.robustness.rho = falsified ? -0.25 : 0.125;
  p.falsification.classification =
      falsified ? analysis::Violation::kGuarantee : analysis::Violation::kNone;
  p.rates = {{100, true, false, -0.5, 2, 1, 2, 2},
             {1000, falsified, false, p.falsification.best.robustness.rho, 4, 2, 2, 2}};
  p.fastest_violated_rate = falsified ? 1000 : 100;
  p.slowest_unfalsified_rate = falsified ? NAN : 1000;
  return p;
}

// report.html of a hand-made run: self-contained, the parameters with the
// limits they sit on, the Jacobian's entries, and a trade-off table whose
// violated row says so (and the others do not).
TEST(TuneReportHtmlTest, TablesMarkTheChosenAndTheViolatedPoints) {
  const std::string dir = APVERIFY_SCENARIO_DIR;
  const analysis::TuneConfig c = analysis::ParseTuneConfig(
      dir + "/tune/test.yaml",
      "name: html_test\nbase: " + dir + "/exp2_narrow_passage.yaml\n"
      "parameters: {E_A_trans: {lower: 3000, upper: 7800}, E_A_max: {lower: 5000, upper: 8000}}\n"
      "objectives: [{metric: position_access}]\nstatic: {samples: 10}\n"
      "falsify: {scenario: " + dir + "/mutants/ap_plus_control.yaml, budget: 2}\n"
      "tradeoff: {margins: [2000, 100]}\n");
  analysis::TuneRunResult r;
  r.fit.usable = r.fit.converged = true;
  r.fit.start = c.problem.initial;
  r.fit.fitted.E_A_max = 7500;
  r.fit.fitted.E_A_trans = 7300;
  r.fit.termination = "CONVERGENCE: test";
  r.fit.jacobian = Eigen::MatrixXd::Zero(3, 2);
  r.fit.jacobian(0, 1) = 0.03125;
  r.fit.residuals = Eigen::VectorXd::Zero(3);
  r.fit.fraction_scale = {4300, 2500};  // E_A_trans, E_A_max
  r.fit.full_report = "Solver Summary <test>";
  r.held = true;
  r.tradeoff.falsify_budget = 2;
  r.tradeoff.points = {Point(2000, false, false, 0.875), Point(500, true, false, 0.9),
                       Point(100, false, true, 0.91)};
  TuneOutputs w;
  w.fitted_certify = true;
  const std::string h = TuneReportHtml(c, "cfg.yaml", r, w, "out", CurrentProvenance());
  EXPECT_THAT(h, HasSubstr("data-verdict=\"pass\""));
  EXPECT_THAT(h, Not(HasSubstr("http")));
  EXPECT_THAT(h, HasSubstr("data-images-loaded"));  // the shared page script
  EXPECT_THAT(h, HasSubstr("<td>E_A_max &lt;= alpha d0 - energy_margin = 7500</td>"));
  EXPECT_THAT(h, HasSubstr("<td>E_A_trans &lt;= E_A_max - energy_gap = 7300</td>"));
  EXPECT_THAT(h, HasSubstr("<td class=\"num\">0.03125</td>"));
  EXPECT_THAT(h, HasSubstr("<td class=\"num\">1.25e-05</td>"));  // 0.03125 / 2500 per J
  EXPECT_THAT(h, HasSubstr("Solver Summary &lt;test&gt;"));
  // The robustness table: one row per point, in order.
  const size_t table = h.find("<table id=\"tradeoff-table\"");
  ASSERT_NE(table, std::string::npos);
  const std::string t = h.substr(table, h.find("</table>", table) - table);
  std::vector<std::string> rows;
  for (size_t at = t.find("<tr><td"); at != std::string::npos; at = t.find("<tr><td", at + 1))
    rows.push_back(t.substr(at, t.find("</tr>", at) - at));
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_THAT(rows[0], HasSubstr("none found"));
  EXPECT_THAT(rows[0], Not(HasSubstr("VIOLATION")));
  EXPECT_THAT(rows[1], HasSubstr("500 (chosen)"));
  EXPECT_THAT(rows[2], HasSubstr("<td class=\"fail violation\">VIOLATION (guarantee)</td>"));
  EXPECT_THAT(rows[2], HasSubstr("-0.25 ✗"));
  EXPECT_THAT(t, HasSubstr("<th>rho at 100 Hz</th><th>rho at 1000 Hz</th>"));
  // The search boundary with its effort, never a "safe rate".
  EXPECT_THAT(t, HasSubstr("<th>search boundary (effort per rate)</th>"));
  EXPECT_THAT(rows[0], HasSubstr("(100, 1000] Hz (2 runs x 2 simulations)"));
  EXPECT_THAT(rows[2], HasSubstr("no clean rate (2 runs x 2 simulations)"));
  EXPECT_THAT(h, Not(HasSubstr("safe rate")));
}

}  // namespace
}  // namespace apverify::reports
