#include "reports/tune_figures.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>

#include "analysis/safety/safety_laws.h"
#include "model/number_format.h"
#include "reports/plots.h"
#include "reports/provenance.h"

namespace apverify::reports {
namespace {

using analysis::Metric;

const char* const kStartColor = "#1f4fbf";  // Table 1 / the start: blue
const char* const kFitColor = "#1a8a1a";    // the fit: green
const char* const kViolationColor = "#d00000";

PlotSeries Line(std::string title, std::vector<double> x, std::vector<double> y,
                const char* color, int dash = 1, double width = 1.5) {
  PlotSeries s;
  s.title = std::move(title);
  s.x = std::move(x);
  s.y = std::move(y);
  s.color = color;
  s.dash = dash;
  s.width = width;
  return s;
}

PlotSeries Points(std::string title, std::vector<double> x, std::vector<double> y,
                  const char* color, int type, double size) {
  PlotSeries s = Line(std::move(title), std::move(x), std::move(y), color);
  s.style = PlotStyle::kPoints;
  s.point_type = type;
  s.point_size = size;
  s.width = 2;
  return s;
}

// One view of the reach map: a box series per class of column.
PlotPanel ReachView(const std::vector<ReachColumn>& columns, double voxel, bool after,
                    const std::string& title, const char* a_label, const char* b_label) {
  struct Class {
    ReachCell cell;
    const char* name;
    const char* color;
  };
  const Class classes[] = {{ReachCell::kReachable, "all reachable", "#9fd49f"},
                           {ReachCell::kRestricted, "some not reachable", "#b8b8b8"},
                           {ReachCell::kGained, "gained by the fit", kFitColor},
                           {ReachCell::kLost, "lost by the fit", "#e08000"}};
  PlotPanel panel;
  panel.title = title;
  panel.xlabel = a_label;
  panel.ylabel = b_label;
  panel.equal_axes = true;
  // The maps' top left corners are empty (the workspace is round).
  panel.legend = "inside top left vertical font \",9\" samplen 1.5";
  for (const Class& k : classes) {
    PlotSeries s;
    s.style = PlotStyle::kBoxes;
    s.box_dx = s.box_dy = 0.45 * voxel;
    s.color = k.color;
    for (const ReachColumn& c : columns) {
      if (c.Cell(after) != k.cell) continue;
      s.x.push_back(c.a);
      s.y.push_back(c.b);
    }
    s.title = std::string(k.name) + " (" + std::to_string(s.x.size()) + ")";
    const bool fit_only = k.cell == ReachCell::kGained || k.cell == ReachCell::kLost;
    if (!(fit_only && (!after || s.x.empty()))) panel.series.push_back(s);
  }
  panel.series.push_back(Points("", {0.0}, {0.0}, "#000000", 1, 2.0));  // the world origin
  return panel;
}

std::string Params(const analysis::ApPlusParams& p) {
  return "E_A_trans " + model::FormatSignificant(p.E_A_trans, 5) + " J, E_A_max " +
         model::FormatSignificant(p.E_A_max, 5) + " J, d_end " +
         model::FormatSignificant(p.d_end, 4) + " m: d* > " +
         model::FormatSignificant(analysis::RequiredDistance(p), 4) + " m";
}

}  // namespace

ReachCell ReachColumn::Cell(bool after) const {
  if (!after) return reachable_before < voxels ? ReachCell::kRestricted : ReachCell::kReachable;
  if (gained > 0) return ReachCell::kGained;
  if (lost > 0) return ReachCell::kLost;
  return reachable_after < voxels ? ReachCell::kRestricted : ReachCell::kReachable;
}

std::vector<ReachColumn> ProjectReach(const std::vector<Eigen::Vector3d>& center, double voxel,
                                      const std::vector<bool>& before,
                                      const std::vector<bool>& after, int axis_a, int axis_b) {
  // The centres lie on the grid (i + 1/2) voxel: the cell's index is floor(c / voxel).
  std::map<std::array<long, 2>, ReachColumn> cells;  // ordered: by (a, b)
  for (size_t i = 0; i < center.size(); ++i) {
    const std::array<long, 2> key{static_cast<long>(std::floor(center[i][axis_a] / voxel)),
                                  static_cast<long>(std::floor(center[i][axis_b] / voxel))};
    ReachColumn& c = cells[key];
    const bool b = i < before.size() && before[i], f = i < after.size() && after[i];
    ++c.voxels;
    c.reachable_before += b ? 1 : 0;
    c.reachable_after += f ? 1 : 0;
    c.gained += f && !b ? 1 : 0;
    c.lost += b && !f ? 1 : 0;
  }
  std::vector<ReachColumn> out;
  out.reserve(cells.size());
  for (auto& [key, c] : cells) {
    c.a = (key[0] + 0.5) * voxel;
    c.b = (key[1] + 0.5) * voxel;
    out.push_back(c);
  }
  return out;
}

std::vector<std::string> TuneFigureHeader(const analysis::TuneConfig& c,
                                          const std::string& config_file) {
  return {"apverify tune " + config_file, "seed " + std::to_string(c.seed), VersionString()};
}

std::string PlotReachMap(const analysis::TuneConfig& c, const std::string& config_file,
                         const analysis::TuneRunResult& r, const std::string& dir) {
  const analysis::StaticSamples& s = r.statics;
  const std::vector<bool> before = analysis::ReachableVoxels(s, r.fit.start);
  const std::vector<bool> after = analysis::ReachableVoxels(s, r.fit.fitted);
  const auto side = ProjectReach(s.voxel_center, s.voxel_size, before, after, 0, 2);
  const auto top = ProjectReach(s.voxel_center, s.voxel_size, before, after, 0, 1);
  PlotFigure fig;
  fig.title = "Where the tracked point is reachable statically (" + std::to_string(c.samples) +
              " configurations, voxels of " + model::FormatNumber(s.voxel_size) +
              " m seen from the side and from above; + the world origin)";
  fig.columns = 2;
  fig.width_px = 1400;
  fig.height_px_per_panel = 560;
  fig.header_comments = TuneFigureHeader(c, config_file);
  const std::string start = "start: " + Params(r.fit.start), fit = "fit: " + Params(r.fit.fitted);
  fig.panels = {ReachView(side, s.voxel_size, false, start, "x [m] (side view)", "z [m]"),
                ReachView(side, s.voxel_size, true, fit, "x [m] (side view)", "z [m]"),
                ReachView(top, s.voxel_size, false, start, "x [m] (top view)", "y [m]"),
                ReachView(top, s.voxel_size, true, fit, "x [m] (top view)", "y [m]")};
  RenderPlot(fig, dir, "reach_map");
  return "reach_map.png";
}

std::string PlotSpeedBudget(const analysis::TuneConfig& c, const std::string& config_file,
                            const analysis::TuneRunResult& r, const std::string& dir) {
  if (r.paths.empty()) return "";
  PlotFigure fig;
  fig.title = "Speed budget along the reference paths: E_A,trans - V_A(d*) against the task's "
              "kinetic energy T (the task is allowed where the budget is above T)";
  fig.header_comments = TuneFigureHeader(c, config_file);
  fig.width_px = 1100;
  for (size_t i = 0; i < r.paths.size(); ++i) {
    std::vector<double> t, task, start, fit;
    int ok_start = 0, ok_fit = 0;
    for (const analysis::PathSample& p : r.paths[i]) {
      const auto budget = [&](const analysis::ApPlusParams& q) {
        return q.E_A_trans - analysis::ApPlusPotential(p.d_star, q.d0, q.alpha);  // eq. (14)
      };
      t.push_back(p.t);
      task.push_back(p.T);
      start.push_back(budget(r.fit.start));
      fit.push_back(budget(r.fit.fitted));
      ok_start += start.back() >= p.T ? 1 : 0;
      ok_fit += fit.back() >= p.T ? 1 : 0;
    }
    const double n = std::max<size_t>(1, r.paths[i].size());
    PlotPanel panel;
    panel.xlabel = "t [s]   (" + (i < c.paths.size() ? c.paths[i].name : std::string("path")) +
                   ": budget covers T at " + model::FormatFixed(100 * ok_start / n, 0) +
                   "% of the samples before, " + model::FormatFixed(100 * ok_fit / n, 0) +
                   "% after)";
    panel.ylabel = "energy [J]";
    panel.legend = "outside right top";
    panel.series = {Line("T = 1/2 qdot' M qdot (task)", t, task, "#000000", 1, 2),
                    Line("E_A,trans - V_A, start", t, start, kStartColor, 2, 1.8),
                    Line("E_A,trans - V_A, fit", t, fit, kFitColor, 1, 1.8)};
    fig.panels.push_back(panel);
  }
  RenderPlot(fig, dir, "speed_budget");
  return "speed_budget.png";
}

std::string PlotSweep(const analysis::TuneConfig& c, const std::string& config_file,
                      const analysis::TuneRunResult& r, const std::string& dir) {
  PlotSeries hard = Line("metric", {}, {}, "#000000");
  PlotSeries smooth = Line("smooth surrogate", {}, {}, "#cc0000", 2);
  for (const analysis::SweepPoint& p : r.sweep) {
    if (!p.feasible) continue;
    hard.x.push_back(p.value);
    hard.y.push_back(p.metric);
    smooth.x.push_back(p.value);
    smooth.y.push_back(p.smooth);
  }
  if (smooth.x.empty()) return "";
  PlotFigure fig;
  fig.title = std::string(analysis::ToString(r.main_metric)) + " against " +
              analysis::ToString(c.plot_param) + " (others at the fit)";
  PlotPanel panel;
  panel.xlabel = analysis::ToString(c.plot_param);
  panel.ylabel = analysis::ToString(r.main_metric);
  panel.series = {hard, smooth};
  double lo = INFINITY, hi = -INFINITY;
  for (const PlotSeries* s : {&hard, &smooth})
    for (double y : s->y) lo = std::min(lo, y), hi = std::max(hi, y);
  if (!(hi > lo)) hi = lo + 1;
  const auto marker = [&](double x, const char* title, const char* color) {
    return Line(title, {x, x}, {lo, hi}, color, 3);
  };
  panel.series.push_back(marker(GetParam(r.fit.start, c.plot_param), "start", "#0000cc"));
  panel.series.push_back(marker(GetParam(r.fit.fitted, c.plot_param), "fitted", "#008800"));
  panel.legend = "bottom right";
  fig.panels = {panel};
  fig.header_comments = TuneFigureHeader(c, config_file);
  const std::string stem = std::string("sweep_") + analysis::ToString(c.plot_param);
  RenderPlot(fig, dir, stem);
  return stem + ".png";
}

std::string PlotTradeoff(const analysis::TuneConfig& c, const std::string& config_file,
                         const analysis::TuneRunResult& r, const std::string& dir) {
  const std::vector<analysis::TradeoffPoint>& pts = r.tradeoff.points;
  if (pts.empty()) return "";
  PlotPanel by_margin;
  by_margin.xlabel = "energy margin V_c_hat - E_A,max [J] (the fit's precondition; smaller to the right)";
  by_margin.ylabel = "reach (fraction)";
  by_margin.reverse_x = true;
  by_margin.legend = "outside right top";
  static const char* colors[] = {"#1f4fbf", "#1a8a1a", "#8a4fbf", "#bf7f1f"};
  int k = 0;
  for (Metric m : {Metric::kPositionAccess, Metric::kConfigAccess, Metric::kSpeedBudget,
                   Metric::kDynamicReach}) {
    if (std::isnan(pts.front().metrics.Hard(m))) continue;
    PlotSeries s = Line(analysis::ToString(m), {}, {}, colors[k++ % 4], 1, 2);
    for (const auto& p : pts) {
      s.x.push_back(p.margin.margin);
      s.y.push_back(p.metrics.Hard(m));
    }
    by_margin.series.push_back(s);
    PlotSeries dots = Points("", s.x, s.y, s.color.c_str(), 7, 1.0);
    by_margin.series.push_back(dots);
  }
  const Metric main = r.main_metric;
  PlotPanel by_rho;
  by_rho.xlabel = "falsifier's best rho (" + std::to_string(r.tradeoff.falsify_budget) +
                  " simulations, the same seed at every point; <= 0 is a violation)";
  by_rho.ylabel = std::string(analysis::ToString(main)) + " (fraction)";
  by_rho.legend = "outside right top";
  PlotSeries curve = Line("points, margin shrinking along the line", {}, {}, "#404040", 1, 1.5);
  PlotSeries chosen_m = Points("chosen (the main fit)", {}, {}, "#000000", 6, 3.0);
  PlotSeries chosen_r = chosen_m;
  PlotSeries bad_m = Points("violation found", {}, {}, kViolationColor, 2, 3.0);
  PlotSeries bad_r = bad_m;
  for (const auto& p : pts) {
    const double rho = p.falsification.best.robustness.rho, y = p.metrics.Hard(main);
    curve.x.push_back(rho);
    curve.y.push_back(y);
    if (p.chosen()) {
      chosen_m.x.push_back(p.margin.margin);
      chosen_m.y.push_back(y);
      chosen_r.x.push_back(rho);
      chosen_r.y.push_back(y);
    }
    if (p.falsification.falsified) {
      bad_m.x.push_back(p.margin.margin);
      bad_m.y.push_back(y);
      bad_r.x.push_back(rho);
      bad_r.y.push_back(y);
    }
  }
  by_rho.series = {curve, Points("", curve.x, curve.y, "#404040", 7, 1.0)};
  double y_lo = INFINITY, y_hi = -INFINITY;
  for (double y : curve.y) y_lo = std::min(y_lo, y), y_hi = std::max(y_hi, y);
  if (std::isfinite(y_lo)) {
    if (!(y_hi > y_lo)) y_lo -= 0.01, y_hi += 0.01;
    by_rho.series.push_back(Line("rho = 0", {0, 0}, {y_lo, y_hi}, kViolationColor, 2, 1));
  }
  for (PlotPanel* panel : {&by_margin, &by_rho}) {
    const bool margin_axis = panel == &by_margin;
    panel->series.push_back(margin_axis ? chosen_m : chosen_r);
    if (!bad_m.x.empty()) panel->series.push_back(margin_axis ? bad_m : bad_r);
  }
  PlotFigure fig;
  fig.title = "Reach against the energy margin and against robustness (" +
              std::to_string(pts.size()) + " fits)";
  fig.header_comments = TuneFigureHeader(c, config_file);
  fig.width_px = 1100;
  fig.height_px_per_panel = 380;
  fig.panels = {by_margin, by_rho};
  RenderPlot(fig, dir, "tradeoff");
  return "tradeoff.png";
}

}  // namespace apverify::reports
