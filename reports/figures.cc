#include "reports/figures.h"

#include <algorithm>
#include <cmath>

#include "analysis/safety/safety_laws.h"
#include "reports/json_report.h"

namespace apverify::reports {
namespace {

using analysis::ExperimentResult;
using analysis::ExperimentRun;

const char* const kApColor = "#000000";    // AP: black, as in the paper
const char* const kApPlusColor = "#d00000";  // AP+: red
const char* const kRefColor = "#00a000";   // reference: green

std::vector<double> Column(const ExperimentRun& run, double (*get)(const analysis::TraceRow&)) {
  std::vector<double> v;
  v.reserve(run.result.trace.size());
  for (const auto& row : run.result.trace) v.push_back(get(row));
  return v;
}

std::vector<double> Times(const ExperimentRun& run) {
  return Column(run, [](const analysis::TraceRow& r) { return r.t; });
}

std::vector<double> Dof(const ExperimentRun& run, int dof, bool nominal, double scale) {
  std::vector<double> v;
  for (const auto& row : run.result.trace)
    v.push_back(scale * (nominal ? row.f_o[dof] : row.f_applied[dof]));
  return v;
}

PlotSeries Series(std::string title, std::vector<double> x, std::vector<double> y,
                           const char* color, int dash, double width = 1.5) {
  PlotSeries s;
  s.title = std::move(title);
  s.x = std::move(x);
  s.y = std::move(y);
  s.color = color;
  s.dash = dash;
  s.width = width;
  return s;
}

std::vector<std::string> Header(const ExperimentResult& e, const Provenance& p) {
  return {"experiment " + e.spec.key + ": " + e.spec.title + " (" + e.spec.scenario_file + ")",
          "parameters ap: " + ParamsToJson(analysis::Method::kAp, e.ap.scenario.params).dump(),
          "parameters ap+: " +
              ParamsToJson(analysis::Method::kApPlus, e.ap_plus.scenario.params).dump(),
          "provenance: " + ProvenanceToJson(p).dump()};
}

}  // namespace

// Figs. 3-5: the plotted joint's nominal (dashed) and applied (solid)
// force/torque, and d*(t) or x_S(t) with its reference.
void PlotExperimentTimeFigure(const ExperimentResult& e, const std::string& dir,
                    const Provenance& prov) {
  const int dof = e.plotted_dof_index;
  const bool revolute = e.spec.plotted_dof != "telescope";
  const std::string unit = revolute ? "kN m" : "kN";
  PlotFigure fig;
  fig.title = "Experiment " + std::to_string(e.spec.number) + ": " + e.spec.title +
              " (AP black, AP+ red; nominal dashed, applied solid)";
  fig.header_comments = Header(e, prov);
  PlotPanel top;
  top.xlabel = "t [s]    (joint torque/force at the joint; the paper plots the " +
               e.spec.paper_quantity + ")";
  top.ylabel = e.spec.plotted_label + " [" + unit + "]";
  top.series.push_back(Series("AP nominal", Times(e.ap), Dof(e.ap, dof, true, 1e-3), kApColor, 2));
  top.series.push_back(Series("AP applied", Times(e.ap), Dof(e.ap, dof, false, 1e-3), kApColor, 1));
  top.series.push_back(Series("AP+ nominal", Times(e.ap_plus), Dof(e.ap_plus, dof, true, 1e-3),
                              kApPlusColor, 2));
  top.series.push_back(Series("AP+ applied", Times(e.ap_plus), Dof(e.ap_plus, dof, false, 1e-3),
                              kApPlusColor, 1));
  PlotPanel bottom;
  bottom.xlabel = "t [s]";
  if (e.spec.lower_plot == analysis::ExperimentPlot::kDistance) {
    bottom.ylabel = "shortest distance d* [m]";
    auto d = [](const analysis::TraceRow& r) { return r.diag.d_star; };
    bottom.series.push_back(Series("AP", Times(e.ap), Column(e.ap, d), kApColor, 1));
    bottom.series.push_back(Series("AP+", Times(e.ap_plus), Column(e.ap_plus, d), kApPlusColor, 1));
    bottom.ymin = 0;
    bottom.ymax = 1.0;
  } else {
    bottom.ylabel = "shovel extension x_S [m]";
    bottom.series.push_back(Series("AP", Times(e.ap), e.ap.x_s, kApColor, 1));
    bottom.series.push_back(Series("AP+", Times(e.ap_plus), e.ap_plus.x_s, kApPlusColor, 1));
    bottom.series.push_back(Series("reference", Times(e.ap_plus), e.ap_plus.x_s_ref, kRefColor, 1));
  }
  fig.panels = {top, bottom};
  RenderPlot(fig, dir, e.spec.figure + "_" + e.spec.key);
}

PlotPanel ZonePanel(const analysis::ApPlusParams& p, double d_right, double e_top) {
  PlotPanel z;
  z.xlabel = "shortest distance d* [m]";
  z.ylabel = "artificial energy E_A [J]";
  z.xmin = 0;
  z.xmax = d_right;
  z.ymin = 0;
  z.ymax = e_top;
  z.rects.push_back({p.d_start, 0, d_right, p.E_A_trans, "#8fd18f", 0.35, "nominal"});
  z.rects.push_back({0, 0, p.d_start, p.E_A_trans, "#f0e060", 0.45, "limited acc."});
  z.rects.push_back({0, p.E_A_trans, d_right, p.E_A_max, "#f0a040", 0.4, "transitional"});
  z.rects.push_back({0, p.E_A_max, d_right, e_top, "#e06060", 0.3, "avoidance"});
  std::vector<double> dx, va, vc;
  for (int k = 0; k <= 150; ++k) {
    const double d = d_right * k / 150.0;
    dx.push_back(d);
    va.push_back(analysis::ApPlusPotential(d, p.d0, p.alpha));  // eq. (14)
    vc.push_back(p.VcHat());
  }
  z.series.push_back(Series("V_A(d*) (eq. 14; E_A >= V_A)", dx, va, "#404040", 3, 2));
  z.series.push_back(Series("V_c_hat = alpha d0", dx, vc, "#0000c0", 2, 1));
  return z;
}

// Fig. 2: the zones of the d*-E_A plane for AP+ (Table 1) with both runs'
// paths drawn over them.
void PlotExperimentZoneFigure(const ExperimentResult& e, const std::string& dir,
                    const Provenance& prov) {
  const analysis::ApPlusParams& p = e.ap_plus.scenario.params.ap_plus;
  double e_top = 1.25 * p.VcHat();
  for (const ExperimentRun* run : {&e.ap, &e.ap_plus})
    if (std::isfinite(run->metrics.max_energy))
      e_top = std::max(e_top, std::min(1.05 * run->metrics.max_energy, 4 * p.VcHat()));
  const double d_right = 1.2;
  PlotFigure fig;
  fig.title = "Experiment " + std::to_string(e.spec.number) +
              ": paths in the d*-E_A plane over the zones of the AP+ run's parameters; AP's E_A uses its own "
              "potential (sum over pairs)";
  fig.header_comments = Header(e, prov);
  fig.height_px_per_panel = 560;
  PlotPanel z = ZonePanel(p, d_right, e_top);
  auto d = [](const analysis::TraceRow& r) { return r.diag.d_star; };
  auto en = [](const analysis::TraceRow& r) { return r.diag.E_A; };
  z.series.push_back(Series("AP", Column(e.ap, d), Column(e.ap, en), kApColor, 1, 2));
  z.series.push_back(Series("AP+", Column(e.ap_plus, d), Column(e.ap_plus, en), kApPlusColor, 1, 2));
  fig.panels = {z};
  RenderPlot(fig, dir, "fig2_zones_" + e.spec.key);
}

// Fig. 2 for the certified parameters: every counted run's path over the
// zones of the d*-E_A plane.
void PlotCertifiedZones(const analysis::Evidence& e, const Provenance& provenance,
                        const std::string& dir) {
  const analysis::ApPlusParams& p = e.params.ap_plus;
  double e_top = 1.25 * p.VcHat();
  for (const analysis::RunEvidence& r : e.runs)
    if (r.counts && std::isfinite(r.max_energy))
      e_top = std::max(e_top, std::min(1.05 * r.max_energy, 4 * p.VcHat()));
  double d_right = 1.5 * p.d0;  // wide enough for the paths, at most 3 d0
  for (const analysis::RunEvidence& r : e.runs)
    for (double d : r.path_d)
      if (r.counts && std::isfinite(d)) d_right = std::max(d_right, std::min(1.05 * d, 3 * p.d0));
  PlotFigure fig;
  fig.title = "Zones of the d*-E_A plane (Fig. 2) for the certified parameters, with every run's path";
  fig.header_comments = {"parameters: " + ParamsToJson(e.method, e.params).dump(),
                         "config: " + e.config_file + " hash " + e.config_hash,
                         "provenance: " + ProvenanceToJson(provenance).dump()};
  fig.height_px_per_panel = 560;
  PlotPanel z = ZonePanel(p, d_right, e_top);
  z.legend = "outside right top";
  static const char* colors[] = {"#d00000", "#0050d0", "#008000", "#a000a0", "#c06000",
                                 "#008080", "#505050", "#806000"};
  int k = 0;
  for (const analysis::RunEvidence& r : e.runs) {
    if (!r.counts || r.path_d.empty()) continue;
    z.series.push_back({r.name, r.path_d, r.path_E, colors[k++ % 8], 1, 1.2});
  }
  fig.panels = {z};
  fig.width_px = 1100;
  RenderPlot(fig, dir, "fig2_zones");
}

}  // namespace apverify::reports
