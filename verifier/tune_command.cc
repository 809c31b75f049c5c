// apverify tune: fits the picked AP+ parameters to targets on the
// reachability metrics with Ceres, sweeps the main parameter, and checks the
// fitted parameters with a falsification run.
#include "verifier/tune_command.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "analysis/falsification/falsifier.h"
#include "analysis/tuning/reachability.h"
#include "analysis/tuning/tuning.h"
#include "reports/atomic_file.h"
#include "reports/counterexample.h"
#include "reports/json_report.h"
#include "reports/plots.h"
#include "reports/provenance.h"
#include "model/description.h"
#include "verifier/commands.h"

namespace apverify::verifier {
namespace {

using analysis::Metric;
using nlohmann::json;

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

json MetricsJson(const analysis::ReachabilityMetrics& m) {
  json j;
  for (int i = 0; i < analysis::kNumMetrics; ++i) {
    const auto metric = static_cast<Metric>(i);
    j[analysis::ToString(metric)] = {{"value", reports::Number(m.Hard(metric))},
                                     {"smooth", reports::Number(m.Smooth(metric))}};
  }
  j["min_speed_scale"] = reports::Number(m.min_speed_scale);
  j["simulations"] = m.simulations;
  j["failed_simulations"] = m.failed_simulations;
  return j;
}

const char* MetricUnit(Metric m) { return m == Metric::kTrackingLag ? " s" : ""; }

}  // namespace

int RunTune(const TuneOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  const analysis::TuneConfig c = analysis::LoadTuneConfig(o.config);
  reports::MakeDirectories(o.out);
  const analysis::TuningProblem& problem = c.problem;
  const Metric main_metric = problem.objectives.front().metric;

  std::string picked;
  for (const auto& f : problem.free) picked += std::string(picked.empty() ? "" : ", ") +
                                               analysis::ToString(f.param);
  std::fprintf(stderr, "tune %s: fitting %s on %s (seed %llu)\n", c.name.c_str(), picked.c_str(),
               c.base_path.c_str(), static_cast<unsigned long long>(c.seed));
  std::fprintf(stderr, "  sampling %d configurations and %zu reference paths...\n", c.samples,
               c.paths.size());
  analysis::ReachabilityEvaluator evaluator(analysis::BuildReachabilitySetup(c));
  const analysis::ReachabilitySetup& setup = evaluator.setup();
  const double setup_s = Seconds(start);
  const std::string plant = !c.plant ? "each scenario's own integrator"
                                     : analysis::PlantName(c.plant) + " (the fast plant)";
  std::fprintf(stderr, "  the tuning's simulations run on %s, %d thread(s)\n", plant.c_str(),
               c.threads);

  const analysis::MetricBatchFunction metric = [&](const std::vector<analysis::MetricPoint>& pts) {
    std::vector<analysis::MetricRequest> requests;
    requests.reserve(pts.size());
    for (const auto& q : pts) requests.push_back({q.params, {q.metric}});
    const std::vector<analysis::ReachabilityMetrics> m = evaluator.Evaluate(requests);
    std::vector<double> values;
    values.reserve(pts.size());
    for (size_t i = 0; i < pts.size(); ++i) values.push_back(m[i].Smooth(pts[i].metric));
    return values;
  };
  std::fprintf(stderr, "  metrics with the start parameters...\n");
  const analysis::ReachabilityMetrics before = evaluator.Evaluate(problem.initial);
  std::fprintf(stderr, "  fitting with Ceres (up to %d iterations)...\n", problem.max_iterations);
  const auto fit_start = std::chrono::steady_clock::now();
  const long sims_before_fit = evaluator.simulations_run();
  const long hits_before_fit = evaluator.cache_hits();
  const analysis::TuneResult r = analysis::Tune(problem, metric);
  const double fit_s = Seconds(fit_start);
  const long fit_simulations = evaluator.simulations_run() - sims_before_fit;
  const long fit_cache_hits = evaluator.cache_hits() - hits_before_fit;
  const analysis::ReachabilityMetrics after = evaluator.Evaluate(r.fitted);

  // The main metric against the main parameter, the others held at the fit.
  std::fprintf(stderr, "  sweeping %s over %d points...\n", analysis::ToString(c.plot_param),
               c.plot_points);
  const analysis::FreeParam* plot_free = nullptr;
  Eigen::VectorXd fitted_values(static_cast<Eigen::Index>(problem.free.size()));
  int plot_index = 0;
  for (size_t i = 0; i < problem.free.size(); ++i) {
    fitted_values[static_cast<Eigen::Index>(i)] = GetParam(r.fitted, problem.free[i].param);
    if (problem.free[i].param == c.plot_param) {
      plot_free = &problem.free[i];
      plot_index = static_cast<int>(i);
    }
  }
  json sweep = json::array();
  reports::PlotSeries smooth_series, hard_series;
  std::vector<double> sweep_values;
  std::vector<analysis::MetricRequest> sweep_requests;
  for (int k = 0; k < c.plot_points; ++k) {
    const double v =
        plot_free->lower + (plot_free->upper - plot_free->lower) * k / (c.plot_points - 1);
    Eigen::VectorXd values = fitted_values;
    values[plot_index] = v;
    sweep_values.push_back(v);
    sweep_requests.push_back({analysis::ProjectFeasible(problem, values), {main_metric}});
  }
  const std::vector<analysis::ReachabilityMetrics> sweep_metrics =
      evaluator.Evaluate(sweep_requests);  // one batch: its simulations in parallel
  for (int k = 0; k < c.plot_points; ++k) {
    const double v = sweep_values[k];
    const analysis::ApPlusParams& p = sweep_requests[k].params;
    const bool feasible = std::abs(GetParam(p, c.plot_param) - v) <= 1e-9 * std::abs(v);
    json point = {{"value", v}, {"feasible", feasible}};
    if (feasible) {
      const auto& m = sweep_metrics[k];
      point["metric"] = reports::Number(m.Hard(main_metric));
      point["smooth"] = reports::Number(m.Smooth(main_metric));
      smooth_series.x.push_back(v);
      smooth_series.y.push_back(m.Smooth(main_metric));
      hard_series.x.push_back(v);
      hard_series.y.push_back(m.Hard(main_metric));
    }
    sweep.push_back(point);
  }
  std::string plot_file;
  if (o.plots && !smooth_series.x.empty()) {
    if (!reports::GnuplotAvailable()) {
      std::fprintf(stderr, "warning: gnuplot not found (Debian package gnuplot-nox): no figure\n");
    } else {
      reports::PlotFigure fig;
      fig.title = std::string(analysis::ToString(main_metric)) + " against " +
                  analysis::ToString(c.plot_param) + " (others at the fit)";
      reports::PlotPanel panel;
      panel.xlabel = analysis::ToString(c.plot_param);
      panel.ylabel = analysis::ToString(main_metric);
      hard_series.title = "metric";
      hard_series.color = "#000000";
      smooth_series.title = "smooth surrogate";
      smooth_series.color = "#cc0000";
      smooth_series.dash = 2;
      panel.series = {hard_series, smooth_series};
      double lo = INFINITY, hi = -INFINITY;
      for (double y : hard_series.y) lo = std::min(lo, y), hi = std::max(hi, y);
      for (double y : smooth_series.y) lo = std::min(lo, y), hi = std::max(hi, y);
      if (!(hi > lo)) hi = lo + 1;
      const auto marker = [&](double x, const char* title, const char* color) {
        reports::PlotSeries s;
        s.title = title;
        s.x = {x, x};
        s.y = {lo, hi};
        s.color = color;
        s.dash = 3;
        return s;
      };
      panel.series.push_back(
          marker(GetParam(r.start, c.plot_param), "start", "#0000cc"));
      panel.series.push_back(marker(GetParam(r.fitted, c.plot_param), "fitted", "#008800"));
      panel.legend = "bottom right";
      fig.panels = {panel};
      fig.header_comments = {"apverify tune " + o.config,
                             "seed " + std::to_string(c.seed),
                             reports::VersionString()};
      const std::string stem = std::string("sweep_") + analysis::ToString(c.plot_param);
      reports::RenderPlot(fig, o.out, stem);
      plot_file = o.out + "/" + stem + ".png";
    }
  }

  // The fitted parameters against the falsifier.
  std::fprintf(stderr, "  falsifying %s with the fitted parameters (budget %ld)...\n",
               c.falsify.scenario_path.c_str(), c.falsify.options.budget);
  analysis::Scenario fal_scenario = c.falsify.scenario;
  fal_scenario.method = analysis::Method::kApPlus;
  fal_scenario.params.ap_plus = r.fitted;
  const auto fal_start = std::chrono::steady_clock::now();
  const analysis::FalsifierResult fr = analysis::Falsify(fal_scenario, c.falsify.options);
  const double fal_s = Seconds(fal_start);
  const bool held = !fr.falsified;
  json cex = nullptr;
  if (fr.falsified) {
    analysis::Counterexample ce = analysis::MakeCounterexample(fal_scenario, c.falsify.options, fr);
    ce.version = reports::VersionString();
    const std::string fitted_falsify = o.out + "/fitted_falsify.yaml";
    ce.scenario_path = std::filesystem::absolute(fitted_falsify).string();
    cex = o.out + "/counterexample.json";
    reports::WriteCounterexample(cex.get<std::string>(), ce);
  }

  // The config the other commands read.
  std::ostringstream comment;
  comment << "AP+ parameters fitted by apverify tune " << o.config << " (seed " << c.seed
          << ", " << reports::VersionString() << ")\n"
          << "tuned: " << picked << "; falsification: " << (held ? "no violation" : "VIOLATED")
          << " in " << fr.simulations << " simulations";
  reports::WriteFileAtomically(o.out + "/fitted_scenario.yaml",
                               analysis::ScenarioWithParamsYaml(c.base_path, r.fitted,
                                                                comment.str()));
  reports::WriteFileAtomically(
      o.out + "/fitted_falsify.yaml",
      analysis::ScenarioWithParamsYaml(c.falsify.scenario_path, r.fitted, comment.str()));
  // The shipped certification is of the built-in M545: only parameters
  // fitted for that robot go into it.
  std::error_code ec;
  const bool builtin = std::filesystem::equivalent(c.base.robot_path,
                                                   model::BuiltinRobotPath(), ec);
  if (builtin)
    reports::WriteFileAtomically(
        o.out + "/fitted_certify.yaml",
        analysis::CertifyConfigWithParamsYaml(DefaultCertifyConfig(), r.fitted, comment.str()));
  else
    std::fprintf(stderr,
                 "note: no fitted_certify.yaml: the shipped certification config is of the "
                 "built-in M545, the tuned robot is %s\n",
                 c.base.robot_path.c_str());
  reports::WriteFileAtomically(o.out + "/ceres_summary.txt", r.full_report);

  analysis::SafetyParams initial_params, fitted_params;
  initial_params.ap_plus = problem.initial;
  fitted_params.ap_plus = r.fitted;
  json j;
  j["config"] = o.config;
  j["name"] = c.name;
  j["seed"] = c.seed;
  j["base"] = c.base_path;
  json tuned = json::object();
  for (const auto& f : problem.free)
    tuned[analysis::ToString(f.param)] = {{"initial", GetParam(problem.initial, f.param)},
                                          {"fitted", GetParam(r.fitted, f.param)},
                                          {"lower", f.lower},
                                          {"upper", f.upper}};
  j["tuned"] = tuned;
  j["initial_parameters"] = reports::ParamsToJson(analysis::Method::kApPlus, initial_params);
  j["fitted_parameters"] = reports::ParamsToJson(analysis::Method::kApPlus, fitted_params);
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
  j["voxels"] = setup.statics.voxel_max_d_star.size();
  j["simulation"] = {{"plant", analysis::PlantName(c.plant)},
                     {"threads", c.threads},
                     {"max_wall_s", c.max_wall_s},
                     {"simulations", evaluator.simulations_run()},
                     {"from_cache", evaluator.cache_hits()},
                     {"simulation_wall_s", evaluator.simulation_cpu_s()},
                     {"falsification_plant", analysis::ToString(c.falsify.scenario.integrator.type)}};
  j["smoothing"] = {{"distance", c.widths.distance},
                    {"energy", c.widths.energy},
                    {"error", c.widths.error}};
  j["metrics_before"] = MetricsJson(before);
  j["metrics_after"] = MetricsJson(after);
  j["ceres"] = {{"initial_cost", reports::Number(r.initial_cost)},
                {"final_cost", reports::Number(r.final_cost)},
                {"iterations", r.iterations},
                {"metric_evaluations", r.evaluations},
                {"simulations", fit_simulations},
                {"simulations_from_cache", fit_cache_hits},
                {"usable", r.usable},
                {"converged", r.converged},
                {"start_fractions", r.start_fractions},
                {"fitted_fractions", r.fitted_fractions},
                {"function_tolerance", problem.function_tolerance},
                {"termination", r.termination},
                {"brief_report", r.brief_report},
                {"fd_step", problem.fd_step},
                {"static_fd_step", problem.static_fd_step},
                {"max_iterations", problem.max_iterations}};
  j["sweep"] = {{"param", analysis::ToString(c.plot_param)},
                {"metric", analysis::ToString(main_metric)},
                {"points", sweep},
                {"figure", plot_file.empty() ? json(nullptr) : json(plot_file)}};
  const analysis::Robustness& b = fr.best.robustness;
  j["falsification"] = {{"scenario", c.falsify.scenario_path},
                        {"optimizer", c.falsify.options.optimizer},
                        {"budget", c.falsify.options.budget},
                        {"seed", c.falsify.options.seed},
                        {"simulations", fr.simulations},
                        {"falsified", fr.falsified},
                        {"held", held},
                        {"classification", fr.classification},
                        {"best_robustness", reports::Number(b.rho)},
                        {"energy_margin", reports::Number(b.energy_margin)},
                        {"distance_margin", reports::Number(b.distance_margin)},
                        {"max_energy", reports::Number(b.max_energy)},
                        {"energy_bound", reports::Number(b.energy_bound)},
                        {"clopper_pearson_upper_95",
                         reports::Number(fr.violation_probability_upper)},
                        {"counterexample", cex}};
  j["outputs"] = {{"fitted_scenario", o.out + "/fitted_scenario.yaml"},
                  {"fitted_falsify", o.out + "/fitted_falsify.yaml"},
                  {"fitted_certify", o.out + "/fitted_certify.yaml"},
                  {"ceres_summary", o.out + "/ceres_summary.txt"}};
  j["wall_time_s"] = {{"setup", setup_s}, {"fit", fit_s}, {"falsify", fal_s},
                      {"total", Seconds(start)}};
  j["provenance"] = reports::ProvenanceToJson(reports::CurrentProvenance());
  reports::WriteJson(o.out + "/tune.json", j);

  if (o.json) {
    std::cout << j.dump(2) << "\n";
  } else {
    std::printf("%s: %s after %d iterations, %ld metric evaluations, %ld simulations (+%ld "
                "from the cache) on %s, %d thread(s) (%.1f s)\n",
                c.name.c_str(), r.usable ? "fitted" : "NO USABLE SOLUTION", r.iterations,
                r.evaluations, fit_simulations, fit_cache_hits, plant.c_str(), c.threads, fit_s);
    std::printf("  Ceres: %s\n", r.termination.c_str());
    std::printf("  Ceres: %s\n", r.brief_report.c_str());
    std::printf("  %-10s %12s %12s %12s\n", "parameter", "start", "fitted", "bounds");
    for (const auto& f : problem.free) {
      char bounds[64];
      std::snprintf(bounds, sizeof bounds, "[%g, %g]", f.lower, f.upper);
      std::printf("  %-10s %12.6g %12.6g %s\n", analysis::ToString(f.param),
                  GetParam(problem.initial, f.param), GetParam(r.fitted, f.param), bounds);
    }
    std::printf("  V_c_hat = alpha d0 = %.6g J, E_A_max = %.6g J (margin >= %g J)\n",
                r.fitted.VcHat(), r.fitted.E_A_max, problem.energy_margin);
    std::printf("  %-16s %10s %10s %s\n", "metric", "before", "after", "");
    for (int i = 0; i < analysis::kNumMetrics; ++i) {
      const auto m = static_cast<Metric>(i);
      if (std::isnan(before.Hard(m))) continue;
      bool objective = false;
      for (const auto& ob : problem.objectives) objective = objective || ob.metric == m;
      std::printf("  %-16s %10.4f %10.4f%s%s\n", analysis::ToString(m), before.Hard(m),
                  after.Hard(m), MetricUnit(m), objective ? "  (objective)" : "");
    }
    std::printf("  falsification (%s on its %s plant, %s, %ld simulations): %s, best rho = %.4f\n",
                c.falsify.scenario_path.c_str(), analysis::ToString(c.falsify.scenario.integrator.type),
                c.falsify.options.optimizer.c_str(), fr.simulations,
                held ? "no violation, the fitted parameters held" : "VIOLATION FOUND",
                b.rho);
    std::printf("  wrote %s/tune.json, fitted_scenario.yaml, fitted_falsify.yaml, fitted_certify.yaml, "
                "ceres_summary.txt%s\n",
                o.out.c_str(), plot_file.empty() ? "" : (", " + plot_file).c_str());
  }
  return held && r.usable ? kOk : kFailed;
}

}  // namespace apverify::verifier
