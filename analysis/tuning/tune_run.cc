#include "analysis/tuning/tune_run.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>

#include "analysis/bounds/enclosure_cache.h"
#include "model/number_format.h"

namespace apverify::analysis {
namespace {

// The sampled-data precondition at the falsification scenario's rate as a
// constraint of every fit (the main one and the trade-off's): the model's
// maxima enclosed at the largest V_c_hat the boxes allow (an upper bound of
// the model's at every smaller one), the peak kept below V_c_hat by 1 % of
// the start's V_c_hat (the room certify's S4 accumulation needs).
TuneConfig WithPrecondition(const TuneConfig& c,
                            const std::function<void(const std::string&)>& stage) {
  TuneConfig out = c;
  const Scenario& s = c.falsify.scenario;
  if (!(s.control_rate > 0) || s.model == nullptr) return out;
  const FreeParam* al = FindFree(c.problem, TunedParam::kAlpha);
  const FreeParam* d0 = FindFree(c.problem, TunedParam::kD0);
  const double energy = (al ? al->upper : c.problem.initial.alpha) *
                        (d0 ? d0->upper : c.problem.initial.d0);
  const bounds::ModelEnclosure e =
      bounds::EncloseModelCached(*s.model, energy, {}, bounds::DefaultCacheDir());
  bool fell_back = false;
  const SampledDataMaxima m = PreconditionMaxima(e, *s.model, &fell_back);
  if (!m.computed || !AllFinite(m)) {
    stage("  the sampled-data precondition does not constrain the fit: " +
          (m.computed ? std::string("its maxima are not finite") : m.why_not));
    return out;
  }
  out.problem.precondition_maxima = std::make_shared<const SampledDataMaxima>(m);
  out.problem.precondition_rate = s.control_rate;
  out.problem.precondition_margin = 0.01 * c.problem.initial.VcHat();
  stage("  the sampled-data precondition at " + model::FormatNumber(s.control_rate) +
        " Hz constrains the fit: peak <= V_c_hat - " +
        model::FormatSignificant(out.problem.precondition_margin, 4) + " J (the model's maxima " +
        (m.verified ? "verified over the joint box" : "estimated: the enclosure did not resolve") +
        " at E = " + model::FormatSignificant(energy, 6) + " J, " + std::to_string(e.boxes) +
        " boxes)");
  return out;
}

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

// The main metric against the main parameter, the others held at the fit,
// as one batch (its simulations in parallel).
std::vector<SweepPoint> Sweep(const TuneConfig& c, const ApPlusParams& fitted, Metric main_metric,
                              ReachabilityEvaluator* evaluator) {
  const TuningProblem& problem = c.problem;
  const FreeParam* plot_free = nullptr;
  Eigen::VectorXd fitted_values(static_cast<Eigen::Index>(problem.free.size()));
  int plot_index = 0;
  for (size_t i = 0; i < problem.free.size(); ++i) {
    fitted_values[static_cast<Eigen::Index>(i)] = GetParam(fitted, problem.free[i].param);
    if (problem.free[i].param == c.plot_param) {
      plot_free = &problem.free[i];
      plot_index = static_cast<int>(i);
    }
  }
  std::vector<double> values;
  std::vector<MetricRequest> requests;
  for (int k = 0; k < c.plot_points; ++k) {
    const double v =
        plot_free->lower + (plot_free->upper - plot_free->lower) * k / (c.plot_points - 1);
    Eigen::VectorXd x = fitted_values;
    x[plot_index] = v;
    values.push_back(v);
    requests.push_back({ProjectFeasible(problem, x), {main_metric}});
  }
  const std::vector<ReachabilityMetrics> metrics = evaluator->Evaluate(requests);
  std::vector<SweepPoint> out;
  for (int k = 0; k < c.plot_points; ++k) {
    SweepPoint p;
    p.value = values[k];
    p.feasible = std::abs(GetParam(requests[k].params, c.plot_param) - p.value) <=
                 1e-9 * std::abs(p.value);
    if (p.feasible) {
      p.metric = metrics[k].Hard(main_metric);
      p.smooth = metrics[k].Smooth(main_metric);
    }
    out.push_back(p);
  }
  return out;
}

// The falsification scenario with the fitted parameters.
Scenario FittedFalsifyScenario(const TuneConfig& c, const ApPlusParams& fitted) {
  Scenario s = SearchScenario(c.falsify.scenario, c.falsify.options);
  s.method = Method::kApPlus;
  s.params.ap_plus = fitted;
  return s;
}

// The metrics before, the fit, the metrics after, the sweep and the
// falsification of the fitted parameters, with their counts and times.
void RunMainStage(const TuneConfig& c, ReachabilityEvaluator* evaluator,
                  const std::function<void(const std::string&)>& stage, TuneRunResult* out) {
  const TuningProblem& problem = c.problem;
  const MetricBatchFunction metric = [&](const std::vector<MetricPoint>& pts) {
    std::vector<MetricRequest> requests;
    requests.reserve(pts.size());
    for (const auto& q : pts) requests.push_back({q.params, {q.metric}});
    const std::vector<ReachabilityMetrics> m = evaluator->Evaluate(requests);
    std::vector<double> values;
    values.reserve(pts.size());
    for (size_t i = 0; i < pts.size(); ++i) values.push_back(m[i].Smooth(pts[i].metric));
    return values;
  };
  stage("  metrics with the start parameters...");
  out->before = evaluator->Evaluate(problem.initial);
  stage("  fitting with Ceres (up to " + std::to_string(problem.max_iterations) +
        " iterations)...");
  const auto fit_start = std::chrono::steady_clock::now();
  const long sims_before_fit = evaluator->simulations_run();
  const long hits_before_fit = evaluator->cache_hits();
  out->fit = Tune(problem, metric);
  out->fit_s = Seconds(fit_start);
  out->fit_simulations = evaluator->simulations_run() - sims_before_fit;
  out->fit_cache_hits = evaluator->cache_hits() - hits_before_fit;
  out->after = evaluator->Evaluate(out->fit.fitted);
  stage(std::string("  sweeping ") + ToString(c.plot_param) + " over " +
        std::to_string(c.plot_points) + " points...");
  out->sweep = Sweep(c, out->fit.fitted, out->main_metric, evaluator);

  stage("  falsifying " + c.falsify.scenario_path + " with the fitted parameters (budget " +
        std::to_string(c.falsify.options.budget) + ")...");
  const Scenario falsify_scenario = FittedFalsifyScenario(c, out->fit.fitted);
  const auto fal_start = std::chrono::steady_clock::now();
  out->falsification = Falsify(falsify_scenario, c.falsify.options);
  out->falsify_s = Seconds(fal_start);
  out->simulations = evaluator->simulations_run();
  out->cache_hits = evaluator->cache_hits();
  out->simulation_cpu_s = evaluator->simulation_cpu_s();
}

}  // namespace

TuneRunResult RunTuning(const TuneConfig& config, const TuneRunHooks& hooks) {
  const auto start = std::chrono::steady_clock::now();
  const auto stage = [&](const std::string& line) {
    if (hooks.on_stage) hooks.on_stage(line);
  };
  const TuneConfig c = WithPrecondition(config, stage);
  TuneRunResult out;
  const TuningProblem& problem = c.problem;
  out.main_metric = problem.objectives.front().metric;
  stage("  sampling " + std::to_string(c.samples) + " configurations and " +
        std::to_string(c.paths.size()) + " reference paths...");
  ReachabilityEvaluator evaluator(BuildReachabilitySetup(c));
  out.setup_s = Seconds(start);
  out.voxels = evaluator.setup().statics.voxel_max_d_star.size();
  stage("  the tuning's simulations run on " +
        (!c.plant ? std::string("each scenario's own integrator")
                  : PlantName(c.plant) + " (the fast plant)") +
        ", " + std::to_string(c.threads) + " thread(s)");

  if (hooks.recall_main && hooks.recall_main(&out)) {
    stage("  the metrics, the fit, the sweep and the falsification of the fitted parameters: "
          "from the journal");
  } else {
    RunMainStage(c, &evaluator, stage, &out);
    if (hooks.record_main) hooks.record_main(out);
  }
  out.falsify_scenario = FittedFalsifyScenario(c, out.fit.fitted);
  out.held = !out.falsification.falsified;
  if (!c.tradeoff.margins.empty()) {
    const std::vector<double>& rates = c.tradeoff.rates;
    const bool own_listed =
        std::find(rates.begin(), rates.end(), c.falsify.scenario.control_rate) != rates.end();
    stage("  trade-off over " + std::to_string(TradeoffMargins(c).size()) +
          " energy margins (fit, metrics, falsification with " +
          std::to_string(c.tradeoff.falsify_budget) + " simulations at " +
          std::to_string(rates.size() + (own_listed ? 0 : 1)) + " rate(s) each), " +
          std::to_string(c.threads) + " thread(s)...");
    const auto t0 = std::chrono::steady_clock::now();
    TradeoffHooks th;
    th.on_point = hooks.on_stage;
    th.recall = hooks.recall_point;
    th.record = hooks.record_point;
    out.tradeoff = RunTradeoff(c, evaluator.setup(), th);
    out.tradeoff_s = Seconds(t0);
  }
  out.statics = evaluator.setup().statics;
  out.paths = evaluator.setup().paths;
  out.total_s = Seconds(start);
  return out;
}

}  // namespace apverify::analysis
