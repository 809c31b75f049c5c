#include "reports/tune_outputs.h"

#include "reports/printf.h"

#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "analysis/falsification/counterexample.h"
#include "analysis/tuning/params_yaml.h"
#include "model/description.h"
#include "model/number_format.h"
#include "reports/atomic_file.h"
#include "reports/counterexample_io.h"
#include "reports/json_report.h"
#include "reports/plots.h"
#include "reports/tune_figures.h"

namespace apverify::reports {
namespace {

using analysis::Metric;
using nlohmann::json;

json MetricsJson(const analysis::ReachabilityMetrics& m);

json TradeoffJson(const analysis::TradeoffResult& t) {
  json points = json::array();
  for (const analysis::TradeoffPoint& p : t.points) {
    json rates = json::array();
    for (const analysis::TradeoffRate& q : p.rates)
      rates.push_back({{"rate", q.rate},
                       {"falsified", q.falsified},
                       {"unresolved", q.unresolved},
                       {"best_robustness", Number(q.best_rho)},
                       {"simulations", q.simulations},
                       {"runs", q.runs},
                       {"runs_planned", q.runs_planned},
                       {"simulations_per_run", q.budget}});
    const analysis::FalsifierResult& f = p.falsification;
    points.push_back(
        {{"energy_margin", p.margin.margin},
         {"chosen", p.chosen()},
         {"E_A_max", p.fit.fitted.E_A_max},
         {"E_A_trans", p.fit.fitted.E_A_trans},
         {"d_end", p.fit.fitted.d_end},
         {"converged", p.fit.converged},
         {"iterations", p.fit.iterations},
         {"final_cost", Number(p.fit.final_cost)},
         {"metrics", MetricsJson(p.metrics)},
         {"falsification",
          {{"falsified", f.falsified},
           {"classification", analysis::ToString(f.classification)},
           {"best_robustness", Number(f.best.robustness.rho)},
           {"simulations", f.simulations},
           {"clopper_pearson_upper_95", Number(f.violation_probability_upper)}}},
         {"rates", rates},
         {"slowest_unfalsified_rate", Number(p.slowest_unfalsified_rate)},
         {"fastest_violated_rate", Number(p.fastest_violated_rate)},
         {"search_boundary", analysis::SearchBoundary(p)},
         {"precondition_peak_J", Number(p.precondition_peak)},
         {"precondition_margin_J", Number(p.fit.fitted.VcHat() - p.precondition_peak)},
         {"wall_s", p.wall_s}});
  }
  return {{"falsify_budget", t.falsify_budget},
          {"falsify_seed", t.falsify_seed},
          {"threads", t.threads},
          {"wall_s", t.wall_s},
          {"points", points}};
}

json SensitivitiesJson(const analysis::TuningProblem& problem, const analysis::TuneResult& fit) {
  json rows = json::array();
  for (Eigen::Index r = 0; r < fit.jacobian.rows(); ++r) {
    json row = json::array();
    for (Eigen::Index i = 0; i < fit.jacobian.cols(); ++i) row.push_back(Number(fit.jacobian(r, i)));
    rows.push_back(row);
  }
  json params = json::array(), binding = json::object();
  const auto limits = analysis::FindBindingLimits(problem, fit.fitted);
  for (size_t i = 0; i < problem.free.size(); ++i) {
    params.push_back(analysis::ToString(problem.free[i].param));
    binding[analysis::ToString(problem.free[i].param)] = limits[i];
  }
  return {{"residuals", analysis::ResidualNames(problem)},
          {"parameters", params},
          {"jacobian_d_residual_d_fraction", rows},
          {"fraction_scale", fit.fraction_scale},
          {"residual_values", std::vector<double>(fit.residuals.data(),
                                                  fit.residuals.data() + fit.residuals.size())},
          {"binding", binding}};
}

json MetricsJson(const analysis::ReachabilityMetrics& m) {
  json j;
  for (int i = 0; i < analysis::kNumMetrics; ++i) {
    const auto metric = static_cast<Metric>(i);
    j[analysis::ToString(metric)] = {{"value", Number(m.Hard(metric))},
                                     {"smooth", Number(m.Smooth(metric))}};
  }
  j["min_speed_scale"] = Number(m.min_speed_scale);
  j["simulations"] = m.simulations;
  j["failed_simulations"] = m.failed_simulations;
  return j;
}

const char* MetricUnit(Metric m) { return m == Metric::kTrackingLag ? " s" : ""; }

std::string Picked(const analysis::TuningProblem& problem) {
  std::string picked;
  for (const auto& f : problem.free)
    picked += std::string(picked.empty() ? "" : ", ") + analysis::ToString(f.param);
  return picked;
}

}  // namespace

TuneOutputs WriteTuneOutputs(const analysis::TuneConfig& c, const std::string& config_file,
                             const analysis::TuneRunResult& r, const std::string& out,
                             const std::string& certify_config, bool plots) {
  TuneOutputs w;
  if (plots && !GnuplotAvailable()) {
    std::fprintf(stderr, "warning: gnuplot not found (Debian package gnuplot-nox): no figures\n");
    plots = false;
  }
  if (plots) {
    const std::string sweep = PlotSweep(c, config_file, r, out);
    if (!sweep.empty()) w.sweep_figure = out + "/" + sweep;
    MakeDirectories(out + "/figures");
    const auto in_figures = [](const std::string& file) {
      return file.empty() ? file : "figures/" + file;
    };
    w.reach_figure = in_figures(PlotReachMap(c, config_file, r, out + "/figures"));
    w.speed_figure = in_figures(PlotSpeedBudget(c, config_file, r, out + "/figures"));
    w.tradeoff_figure = in_figures(PlotTradeoff(c, config_file, r, out + "/figures"));
  }
  const analysis::FalsifierResult& fr = r.falsification;
  if (fr.falsified) {
    analysis::Counterexample ce =
        analysis::MakeCounterexample(r.falsify_scenario, c.falsify.options, fr);
    ce.version = VersionString();
    ce.scenario_path = std::filesystem::absolute(out + "/fitted_falsify.yaml").string();
    w.counterexample = out + "/counterexample.json";
    WriteCounterexample(w.counterexample, ce);
  }
  // The configs the other commands read.
  std::ostringstream comment;
  comment << "AP+ parameters fitted by apverify tune " << config_file << " (seed " << c.seed
          << ", " << VersionString() << ")\n"
          << "tuned: " << Picked(c.problem) << "; falsification: "
          << (r.held ? "no violation" : "VIOLATED") << " in " << fr.simulations << " simulations";
  const analysis::ApPlusParams& fitted = r.fit.fitted;
  WriteFileAtomically(out + "/fitted_scenario.yaml",
                      analysis::ScenarioWithParamsYaml(c.base_path, fitted, comment.str()));
  WriteFileAtomically(out + "/fitted_falsify.yaml",
                      analysis::ScenarioWithParamsYaml(c.falsify.scenario_path, fitted,
                                                       comment.str()));
  w.fitted_certify = !certify_config.empty();
  if (w.fitted_certify)
    WriteFileAtomically(out + "/fitted_certify.yaml",
                        analysis::CertifyConfigWithParamsYaml(certify_config, fitted,
                                                              comment.str()));
  WriteFileAtomically(out + "/ceres_summary.txt", r.fit.full_report);
  return w;
}

json TuneJson(const analysis::TuneConfig& c, const std::string& config_file,
              const analysis::TuneRunResult& r, const TuneOutputs& w, const std::string& out,
              const Provenance& provenance) {
  const analysis::TuningProblem& problem = c.problem;
  json sweep = json::array();
  for (const analysis::SweepPoint& p : r.sweep) {
    json point = {{"value", p.value}, {"feasible", p.feasible}};
    if (p.feasible) {
      point["metric"] = Number(p.metric);
      point["smooth"] = Number(p.smooth);
    }
    sweep.push_back(point);
  }
  analysis::SafetyParams initial_params, fitted_params;
  initial_params.ap_plus = problem.initial;
  fitted_params.ap_plus = r.fit.fitted;
  json j;
  j["config"] = config_file;
  j["name"] = c.name;
  j["seed"] = c.seed;
  j["base"] = c.base_path;
  json tuned = json::object();
  for (const auto& f : problem.free)
    tuned[analysis::ToString(f.param)] = {{"initial", GetParam(problem.initial, f.param)},
                                          {"fitted", GetParam(r.fit.fitted, f.param)},
                                          {"lower", f.lower},
                                          {"upper", f.upper}};
  j["tuned"] = tuned;
  j["initial_parameters"] = ParamsToJson(analysis::Method::kApPlus, initial_params);
  j["fitted_parameters"] = ParamsToJson(analysis::Method::kApPlus, fitted_params);
  j["constraints"] = {{"energy_margin", problem.energy_margin},
                      {"energy_gap", problem.energy_gap},
                      {"distance_gap", problem.distance_gap}};
  json objectives = json::array();
  for (const auto& ob : problem.objectives)
    objectives.push_back(
        {{"metric", analysis::ToString(ob.metric)}, {"target", ob.target}, {"weight", ob.weight}});
  j["objectives"] = objectives;
  j["prior_weight"] = problem.prior_weight;
  j["samples"] = c.samples;
  j["voxel"] = c.voxel;
  j["voxels"] = r.voxels;
  j["simulation"] = {{"plant", analysis::PlantName(c.plant)},
                     {"threads", c.threads},
                     {"max_wall_s", c.max_wall_s},
                     {"simulations", r.simulations},
                     {"from_cache", r.cache_hits},
                     {"simulation_wall_s", r.simulation_cpu_s},
                     {"falsification_plant", analysis::ToString(c.falsify.scenario.integrator.type)}};
  j["smoothing"] = {{"distance", c.widths.distance},
                    {"energy", c.widths.energy},
                    {"error", c.widths.error}};
  j["metrics_before"] = MetricsJson(r.before);
  j["metrics_after"] = MetricsJson(r.after);
  j["ceres"] = {{"initial_cost", Number(r.fit.initial_cost)},
                {"final_cost", Number(r.fit.final_cost)},
                {"iterations", r.fit.iterations},
                {"metric_evaluations", r.fit.evaluations},
                {"simulations", r.fit_simulations},
                {"simulations_from_cache", r.fit_cache_hits},
                {"usable", r.fit.usable},
                {"converged", r.fit.converged},
                {"start_fractions", r.fit.start_fractions},
                {"fitted_fractions", r.fit.fitted_fractions},
                {"function_tolerance", problem.function_tolerance},
                {"termination", r.fit.termination},
                {"brief_report", r.fit.brief_report},
                {"fd_step", problem.fd_step},
                {"static_fd_step", problem.static_fd_step},
                {"max_iterations", problem.max_iterations}};
  j["sensitivities"] = SensitivitiesJson(problem, r.fit);
  j["sweep"] = {{"param", analysis::ToString(c.plot_param)},
                {"metric", analysis::ToString(r.main_metric)},
                {"points", sweep},
                {"figure", w.sweep_figure.empty() ? json(nullptr) : json(w.sweep_figure)}};
  const analysis::FalsifierResult& fr = r.falsification;
  const analysis::Robustness& b = fr.best.robustness;
  j["falsification"] = {{"scenario", c.falsify.scenario_path},
                        {"optimizer", analysis::ToString(c.falsify.options.optimizer)},
                        {"budget", c.falsify.options.budget},
                        {"seed", c.falsify.options.seed},
                        {"simulations", fr.simulations},
                        {"falsified", fr.falsified},
                        {"held", r.held},
                        {"classification", analysis::ToString(fr.classification)},
                        {"best_robustness", Number(b.rho)},
                        {"energy_margin", Number(b.energy_margin)},
                        {"distance_margin", Number(b.distance_margin)},
                        {"max_energy", Number(b.max_energy)},
                        {"energy_bound", Number(b.energy_bound)},
                        {"clopper_pearson_upper_95",
                         Number(fr.violation_probability_upper)},
                        {"counterexample", w.counterexample.empty() ? json(nullptr) : json(w.counterexample)}};
  if (!r.tradeoff.points.empty()) j["tradeoff"] = TradeoffJson(r.tradeoff);
  j["outputs"] = {{"report", out + "/report.html"},
                  {"fitted_scenario", out + "/fitted_scenario.yaml"},
                  {"fitted_falsify", out + "/fitted_falsify.yaml"},
                  {"fitted_certify",
                   w.fitted_certify ? json(out + "/fitted_certify.yaml") : json(nullptr)},
                  {"ceres_summary", out + "/ceres_summary.txt"}};
  if (!w.certify_verdict.empty())
    j["certification"] = {{"verdict", w.certify_verdict},
                          {"config", out + "/fitted_certify.yaml"},
                          {"report", out + "/" + w.certify_report},
                          {"evidence", out + "/certify/evidence.json"}};
  j["wall_time_s"] = {{"setup", r.setup_s}, {"fit", r.fit_s}, {"falsify", r.falsify_s},
                      {"tradeoff", r.tradeoff_s}, {"total", r.total_s}};
  j["provenance"] = ProvenanceToJson(provenance);
  return j;
}

std::string TuneSummaryText(const analysis::TuneConfig& c, const analysis::TuneRunResult& r,
                            const TuneOutputs& w, const std::string& out) {
  const analysis::TuningProblem& problem = c.problem;
  const std::string plant = !c.plant ? "each scenario's own integrator"
                                     : analysis::PlantName(c.plant) + " (the fast plant)";
  std::string t;
  t += Printf("%s: %s after %d iterations, %ld metric evaluations, %ld simulations (+%ld "
              "from the cache) on %s, %d thread(s) (%.1f s)\n",
              c.name.c_str(), r.fit.usable ? "fitted" : "NO USABLE SOLUTION", r.fit.iterations,
              r.fit.evaluations, r.fit_simulations, r.fit_cache_hits, plant.c_str(), c.threads, r.fit_s);
  t += Printf("  Ceres: %s\n", r.fit.termination.c_str());
  t += Printf("  Ceres: %s\n", r.fit.brief_report.c_str());
  t += Printf("  %-10s %12s %12s %12s\n", "parameter", "start", "fitted", "bounds");
  for (const auto& f : problem.free) {
    char bounds[64];
    std::snprintf(bounds, sizeof bounds, "[%g, %g]", f.lower, f.upper);
    t += Printf("  %-10s %12.6g %12.6g %s\n", analysis::ToString(f.param),
                GetParam(problem.initial, f.param), GetParam(r.fit.fitted, f.param), bounds);
  }
  t += Printf("  V_c_hat = alpha d0 = %.6g J, E_A_max = %.6g J (margin >= %g J)\n",
              r.fit.fitted.VcHat(), r.fit.fitted.E_A_max, problem.energy_margin);
  t += Printf("  %-16s %10s %10s %s\n", "metric", "before", "after", "");
  for (int i = 0; i < analysis::kNumMetrics; ++i) {
    const auto m = static_cast<Metric>(i);
    if (std::isnan(r.before.Hard(m))) continue;
    bool objective = false;
    for (const auto& ob : problem.objectives) objective = objective || ob.metric == m;
    t += Printf("  %-16s %10.4f %10.4f%s%s\n", analysis::ToString(m), r.before.Hard(m),
                r.after.Hard(m), MetricUnit(m), objective ? "  (objective)" : "");
  }
  t += Printf("  falsification (%s on its %s plant, %s, %ld simulations): %s, best rho = %.4f\n",
              c.falsify.scenario_path.c_str(), analysis::ToString(c.falsify.scenario.integrator.type),
              analysis::ToString(c.falsify.options.optimizer), r.falsification.simulations,
              r.held ? "no violation, the fitted parameters held" : "VIOLATION FOUND",
              r.falsification.best.robustness.rho);
  if (!r.tradeoff.points.empty()) {
    t += Printf("  trade-off (%zu fits, falsification %ld simulations each, %d thread(s), %.1f s):\n",
                r.tradeoff.points.size(), r.tradeoff.falsify_budget, r.tradeoff.threads,
                r.tradeoff.wall_s);
    t += Printf("  %10s %9s %9s %15s %12s %12s %10s %10s  %s\n", "margin [J]", "E_A_max",
                "E_A_trans", analysis::ToString(r.main_metric), "speed_budget",
                "precond. [J]", "best rho", "violation", "search boundary (effort per rate)");
    for (const analysis::TradeoffPoint& p : r.tradeoff.points)
      t += Printf("  %10.0f %9.0f %9.0f %15.4f %12.4f %12s %10.4f %10s  %s%s\n", p.margin.margin,
                  p.fit.fitted.E_A_max, p.fit.fitted.E_A_trans, p.metrics.Hard(r.main_metric),
                  p.metrics.Hard(Metric::kSpeedBudget),
                  std::isfinite(p.precondition_peak)
                      ? model::FormatSignificant(p.fit.fitted.VcHat() - p.precondition_peak, 4).c_str()
                      : "-",
                  p.falsification.best.robustness.rho, p.falsification.falsified ? "FOUND" : "none",
                  analysis::SearchBoundary(p).c_str(), p.chosen() ? "  (chosen)" : "");
  }
  if (!w.certify_verdict.empty())
    t += Printf("  certification of the chosen point: %s (%s/%s)\n",
                w.certify_verdict == "pass" ? "PASS" : "FAIL", out.c_str(),
                w.certify_report.c_str());
  t += Printf("  wrote %s/report.html, tune.json, fitted_scenario.yaml, fitted_falsify.yaml, "
              "%sceres_summary.txt%s\n",
              out.c_str(), w.fitted_certify ? "fitted_certify.yaml, " : "",
              w.sweep_figure.empty() ? "" : (", " + w.sweep_figure).c_str());
  return t;
}

}  // namespace apverify::reports
