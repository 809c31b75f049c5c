// apverify experiment: the three comparison experiments, AP against AP+, on
// the built-in M545 (traces, summary.json, a Markdown table and the plots).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>

#include <nlohmann/json.hpp>

#include "analysis/simulation/experiments.h"
#include "analysis/safety/safety_laws.h"
#include "reports/atomic_file.h"
#include "reports/json_report.h"
#include "reports/plots.h"
#include "verifier/commands.h"
#include "verifier/common.h"
#include "verifier/experiment_outputs.h"

#ifndef APVERIFY_SCENARIO_DIR
#define APVERIFY_SCENARIO_DIR "analysis/scenarios"
#endif

namespace apverify::verifier {
namespace {

using analysis::ExperimentResult;
using analysis::ExperimentRun;
using nlohmann::json;
using reports::Number;

const char* const kApColor = "#000000";    // AP: black, as in the paper
const char* const kApPlusColor = "#d00000";  // AP+: red
const char* const kRefColor = "#00a000";   // reference: green

const char* const kXsDefinition =
    "x_S: coordinate of the tracked shovel point along the cabin's x axis (horizontal, in the "
    "boom's plane, pointing where the excavator faces) = sqrt(r^2 - b^2), r the point's "
    "horizontal distance from the slewing axis, b the boom plane's offset from it; the "
    "reference's x_S uses the same formula";
const char* const kDeflectionDefinition =
    "peak_deflection: max over the trace of |x_S - x_S,ref| [m]";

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

reports::PlotSeries Series(std::string title, std::vector<double> x, std::vector<double> y,
                           const char* color, int dash, double width = 1.5) {
  reports::PlotSeries s;
  s.title = std::move(title);
  s.x = std::move(x);
  s.y = std::move(y);
  s.color = color;
  s.dash = dash;
  s.width = width;
  return s;
}

std::vector<std::string> Header(const ExperimentResult& e, const reports::Provenance& p) {
  return {"experiment " + e.spec.key + ": " + e.spec.title + " (" + e.spec.scenario_file + ")",
          "parameters ap: " + reports::ParamsToJson(analysis::Method::kAp, e.ap.scenario.params).dump(),
          "parameters ap+: " +
              reports::ParamsToJson(analysis::Method::kApPlus, e.ap_plus.scenario.params).dump(),
          "provenance: " + reports::ProvenanceToJson(p).dump()};
}

}  // namespace

json ExperimentRunJson(const ExperimentRun& run, bool passage) {
  const analysis::ExperimentMetrics& m = run.metrics;
  json j;
  j["method"] = analysis::ToString(run.method);
  j["min_distance"] = Number(m.min_distance);
  j["final_distance"] = Number(m.final_distance);
  j["max_energy"] = Number(m.max_energy);
  j["energy_bound"] = Number(run.result.energy_bound);
  j["collided"] = m.collided;
  j["first_contact_time"] = Number(m.first_contact_time);
  j["max_tracking_error"] = Number(m.max_tracking_error);
  j["final_tracking_error"] = Number(m.final_tracking_error);
  j["peak_deflection"] = Number(m.peak_deflection);
  j["min_x_s"] = Number(m.min_x_s);
  j["final_x_s"] = Number(m.final_x_s);
  j["final_x_s_ref"] = Number(m.final_x_s_ref);
  j["pull_back_time"] = Number(m.pull_back_time);
  j["resumed_tracking"] = m.resumed_tracking;
  if (passage) {
    j["entered_passage"] = m.entered_passage;
    j["final_in_passage"] = m.final_in_passage;
  }
  j["saturated"] = m.saturated;
  j["completed"] = m.completed;
  j["failure"] = run.result.failure;
  j["duration"] = run.scenario.duration;
  j["wall_time_s"] = run.result.wall_time_s;
  j["parameters"] = reports::ParamsToJson(run.method, run.scenario.params);
  return j;
}

// Figs. 3-5: the plotted joint's nominal (dashed) and applied (solid)
// force/torque, and d*(t) or x_S(t) with its reference.
void PlotExperimentTimeFigure(const ExperimentResult& e, const std::string& dir,
                    const reports::Provenance& prov) {
  const int dof = e.plotted_dof_index;
  const bool revolute = e.spec.plotted_dof != "telescope";
  const std::string unit = revolute ? "kN m" : "kN";
  reports::PlotFigure fig;
  fig.title = "Experiment " + std::to_string(e.spec.number) + ": " + e.spec.title +
              " (AP black, AP+ red; nominal dashed, applied solid)";
  fig.header_comments = Header(e, prov);
  reports::PlotPanel top;
  top.xlabel = "t [s]    (joint torque/force at the joint; the paper plots the " +
               e.spec.paper_quantity + ")";
  top.ylabel = e.spec.plotted_label + " [" + unit + "]";
  top.series.push_back(Series("AP nominal", Times(e.ap), Dof(e.ap, dof, true, 1e-3), kApColor, 2));
  top.series.push_back(Series("AP applied", Times(e.ap), Dof(e.ap, dof, false, 1e-3), kApColor, 1));
  top.series.push_back(Series("AP+ nominal", Times(e.ap_plus), Dof(e.ap_plus, dof, true, 1e-3),
                              kApPlusColor, 2));
  top.series.push_back(Series("AP+ applied", Times(e.ap_plus), Dof(e.ap_plus, dof, false, 1e-3),
                              kApPlusColor, 1));
  reports::PlotPanel bottom;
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
  reports::RenderPlot(fig, dir, e.spec.figure + "_" + e.spec.key);
}

reports::PlotPanel ZonePanel(const analysis::ApPlusParams& p, double d_right, double e_top) {
  reports::PlotPanel z;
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
                    const reports::Provenance& prov) {
  const analysis::ApPlusParams& p = e.ap_plus.scenario.params.ap_plus;
  double e_top = 1.25 * p.VcHat();
  for (const ExperimentRun* run : {&e.ap, &e.ap_plus})
    if (std::isfinite(run->metrics.max_energy))
      e_top = std::max(e_top, std::min(1.05 * run->metrics.max_energy, 4 * p.VcHat()));
  const double d_right = 1.2;
  reports::PlotFigure fig;
  fig.title = "Experiment " + std::to_string(e.spec.number) +
              ": paths in the d*-E_A plane over the zones of the AP+ run's parameters; AP's E_A uses its own "
              "potential (sum over pairs)";
  fig.header_comments = Header(e, prov);
  fig.height_px_per_panel = 560;
  reports::PlotPanel z = ZonePanel(p, d_right, e_top);
  auto d = [](const analysis::TraceRow& r) { return r.diag.d_star; };
  auto en = [](const analysis::TraceRow& r) { return r.diag.E_A; };
  z.series.push_back(Series("AP", Column(e.ap, d), Column(e.ap, en), kApColor, 1, 2));
  z.series.push_back(Series("AP+", Column(e.ap_plus, d), Column(e.ap_plus, en), kApPlusColor, 1, 2));
  fig.panels = {z};
  reports::RenderPlot(fig, dir, "fig2_zones_" + e.spec.key);
}

int RunExperimentCommand(const ExperimentCommandOptions& o) {
  std::vector<int> numbers;
  if (o.which == "all")
    numbers = {1, 2, 3};
  else if (o.which == "1" || o.which == "2" || o.which == "3")
    numbers = {o.which[0] - '0'};
  else
    throw UsageError("experiment = " + o.which + "; must be 1, 2, 3 or all");
  if (o.plots && !reports::GnuplotAvailable())
    throw UsageError(
        "gnuplot not found on the PATH: the plots need it (Debian: apt-get install "
        "gnuplot-nox), or pass --no-plots");
  const std::string scenario_dir = o.scenarios.empty() ? APVERIFY_SCENARIO_DIR : o.scenarios;
  reports::MakeDirectories(o.out);
  const reports::Provenance prov = reports::CurrentProvenance();

  std::vector<ExperimentResult> results;
  for (int number : numbers) {
    const analysis::ExperimentSpec& spec = analysis::FindExperiment(number);
    analysis::ExperimentOptions opt;
    opt.duration = o.duration;
    opt.max_wall_s = o.max_wall_s;
    long last = -1;
    opt.on_tick = [&](analysis::Method m, const analysis::TraceRow& row) {
      const long ms = static_cast<long>(row.t * 10);
      if (ms == last) return;
      last = ms;
      char extra[96];
      std::snprintf(extra, sizeof extra, " %s t = %.1f s  d* = %.3f m", analysis::ToString(m),
                    row.t, row.diag.d_star);
      ProgressLine(spec.key, number, static_cast<long>(numbers.back()), extra);
    };
    results.push_back(analysis::RunExperiment(spec, scenario_dir, opt));
    const ExperimentResult& e = results.back();

    std::vector<std::string> names = e.dof_names;
    for (const ExperimentRun* run : {&e.ap, &e.ap_plus}) {
      const std::string run_dir = o.out + "/" + spec.key + "/" + analysis::ToString(run->method);
      reports::MakeDirectories(run_dir);
      reports::WriteFileAtomically(run_dir + "/trace.csv",
                                   analysis::TraceToCsv(names, run->result.trace));
      reports::WriteJson(run_dir + "/summary.json",
                         reports::SimulationSummaryJson(run->scenario, run->result, prov));
    }
    if (o.plots) {
      PlotExperimentTimeFigure(e, o.out, prov);
      PlotExperimentZoneFigure(e, o.out, prov);
    }
  }

  json summary;
  summary["provenance"] = reports::ProvenanceToJson(prov);
  summary["scenario_dir"] = scenario_dir;
  summary["definitions"] = {{"x_S", kXsDefinition}, {"peak_deflection", kDeflectionDefinition},
                            {"pull_back_time",
                             "first time the plotted joint's applied force/torque exceeds its "
                             "gravity compensation while the nominal command is below it"}};
  summary["parameters"] = {
      {"ap", reports::ParamsToJson(analysis::Method::kAp, analysis::SafetyParams{})},
      {"ap+", reports::ParamsToJson(analysis::Method::kApPlus, analysis::SafetyParams{})}};
  for (const ExperimentResult& e : results) {
    const analysis::TaskPdParams& c = e.ap_plus.scenario.controller.task_pd;
    json j;
    j["title"] = e.spec.title;
    j["scenario_file"] = e.ap_plus.scenario.source;
    j["controller"] = {{"type", "task_pd"},
                       {"kp", {c.kp[0], c.kp[1], c.kp[2]}},
                       {"kd", {c.kd[0], c.kd[1], c.kd[2]}},
                       {"null_kp", c.null_kp},
                       {"null_kd", c.null_kd},
                       {"dls_damping", c.dls_damping}};
    j["plotted_joint"] = e.spec.plotted_dof;
    if (e.spec.has_passage) j["passage_tolerance"] = e.spec.passage_tolerance;
    j["resume_tolerance"] = e.spec.resume_tolerance;
    j["ap"] = ExperimentRunJson(e.ap, e.spec.has_passage);
    j["ap+"] = ExperimentRunJson(e.ap_plus, e.spec.has_passage);
    summary[e.spec.key] = j;
  }
  reports::WriteJson(o.out + "/summary.json", summary);
  const std::string table = "<!-- apverify experiment " + o.which + ", " +
                            reports::VersionString() + ", " + prov.date_utc +
                            "; Table 1 parameters for both methods -->\n" +
                            analysis::ExperimentTableMarkdown(results);
  reports::WriteFileAtomically(o.out + "/table.md", table);

  if (o.json) {
    std::cout << summary.dump(2) << "\n";
  } else {
    std::cout << table;
    std::printf("wrote %s/summary.json, %s/table.md, the traces (%s/expN/METHOD/)%s\n",
                o.out.c_str(), o.out.c_str(), o.out.c_str(),
                o.plots ? " and the plots (figN_expN.png, fig2_zones_expN.png)" : "");
  }
  bool ok = true;
  for (const ExperimentResult& e : results)
    ok = ok && e.ap.result.completed && e.ap_plus.result.completed;
  return ok ? kOk : kFailed;
}

}  // namespace apverify::verifier
