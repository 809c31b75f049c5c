#include "analysis/tuning/tradeoff.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "analysis/falsification/rate_search.h"
#include "analysis/falsification/statistics.h"
#include "model/number_format.h"
#include "model/file_hash.h"

namespace apverify::analysis {
namespace {

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

// One point, on one thread: the fit (its own evaluator, one thread: the
// figures do not depend on it), the metrics, the falsifications.
TradeoffPoint RunPoint(const TuneConfig& c, const ReachabilitySetup& setup,
                       const TradeoffMargin& margin, uint64_t seed) {
  const auto start = std::chrono::steady_clock::now();
  TradeoffPoint out;
  out.margin = margin;
  ReachabilitySetup own = setup;
  own.threads = 1;
  ReachabilityEvaluator evaluator(std::move(own));
  TuningProblem problem = c.problem;
  problem.energy_margin = margin.margin;
  const MetricBatchFunction metric = [&](const std::vector<MetricPoint>& pts) {
    std::vector<MetricRequest> requests;
    requests.reserve(pts.size());
    for (const auto& q : pts) requests.push_back({q.params, {q.metric}});
    const std::vector<ReachabilityMetrics> m = evaluator.Evaluate(requests);
    std::vector<double> values;
    values.reserve(pts.size());
    for (size_t i = 0; i < pts.size(); ++i) values.push_back(m[i].Smooth(pts[i].metric));
    return values;
  };
  out.fit = Tune(problem, metric);
  out.precondition_peak = PreconditionPeak(problem, out.fit.fitted);
  out.metrics = evaluator.Evaluate(out.fit.fitted);

  FalsifierOptions fo = c.falsify.options;
  fo.budget = c.tradeoff.falsify_budget;
  fo.seed = seed;
  fo.threads = 1;
  fo.on_progress = nullptr;
  Scenario s = SearchScenario(c.falsify.scenario, fo);
  s.method = Method::kApPlus;
  s.params.ap_plus = out.fit.fitted;
  out.falsification = Falsify(s, fo);
  // The listed rates and the scenario's own, each searched as certify's rate
  // search searches a rate: independent runs, every violation replayed.
  std::vector<double> rates = c.tradeoff.rates;
  if (s.control_rate > 0 && std::find(rates.begin(), rates.end(), s.control_rate) == rates.end())
    rates.insert(std::upper_bound(rates.begin(), rates.end(), s.control_rate), s.control_rate);
  RateSearchOptions ro;
  ro.search = fo;
  ro.budget = c.tradeoff.falsify_budget;
  ro.runs = c.tradeoff.rate_runs;
  ro.master_seed = seed;  // the same inputs at every point and rate
  ro.label = "tradeoff/rate";
  ro.threads = 1;         // the points run in parallel
  for (double rate : rates) {
    const RateSearchResult r = SearchAtRate(s, rate, ro);
    TradeoffRate q;
    q.rate = rate;
    q.falsified = r.falsified();
    q.unresolved = !r.falsified() && !r.disagreements().empty();
    q.best_rho = r.best_rho;
    q.simulations = r.simulations;
    q.runs = static_cast<int>(r.runs.size());
    q.runs_planned = ro.runs;
    q.budget = ro.budget;
    out.rates.push_back(q);
  }
  for (auto it = out.rates.rbegin();
       it != out.rates.rend() && !it->falsified && !it->unresolved; ++it)
    out.slowest_unfalsified_rate = it->rate;
  for (auto it = out.rates.rbegin(); it != out.rates.rend(); ++it) {
    if (it->falsified) {
      out.fastest_violated_rate = it->rate;
      break;
    }
  }
  out.wall_s = Seconds(start);
  return out;
}

std::string PointLine(const TradeoffPoint& p, size_t done, size_t total) {
  char line[200];
  std::snprintf(line, sizeof line,
                "  trade-off %zu/%zu: margin %.0f J%s: E_A_max %.0f J, position_access %.3f, "
                "best rho %.4f%s (%.1f s)",
                done, total, p.margin.margin, p.chosen() ? " (chosen)" : "", p.fit.fitted.E_A_max,
                p.metrics.Hard(Metric::kPositionAccess), p.falsification.best.robustness.rho,
                p.falsification.falsified ? ", VIOLATION" : "", p.wall_s);
  return line;
}

}  // namespace

std::string SearchBoundary(const TradeoffPoint& p) {
  if (p.rates.empty()) return "not searched";
  const TradeoffRate& q = p.rates.back();
  const std::string effort = std::to_string(q.runs_planned) + " runs x " +
                             std::to_string(q.budget) + " simulations";
  const auto hz = [](double r) { return model::FormatNumber(r); };
  if (!std::isfinite(p.slowest_unfalsified_rate)) return "no clean rate (" + effort + ")";
  if (!std::isfinite(p.fastest_violated_rate))
    return "none violated from " + hz(p.slowest_unfalsified_rate) + " Hz (" + effort + ")";
  return "(" + hz(p.fastest_violated_rate) + ", " + hz(p.slowest_unfalsified_rate) + "] Hz (" +
         effort + ")";
}

std::vector<TradeoffMargin> TradeoffMargins(const TuneConfig& c) {
  std::vector<TradeoffMargin> out;
  if (c.tradeoff.margins.empty()) return out;
  for (double m : c.tradeoff.margins)
    out.push_back({m, m == c.problem.energy_margin ? MarginSource::kChosen : MarginSource::kConfig});
  const bool listed = std::any_of(out.begin(), out.end(), [](const TradeoffMargin& m) {
    return m.source == MarginSource::kChosen;
  });
  if (!listed) out.push_back({c.problem.energy_margin, MarginSource::kChosen});
  std::stable_sort(out.begin(), out.end(), [](const TradeoffMargin& a, const TradeoffMargin& b) {
    return a.margin > b.margin;
  });
  return out;
}

TradeoffResult RunTradeoff(const TuneConfig& c, const ReachabilitySetup& setup,
                           const TradeoffHooks& hooks) {
  const auto start = std::chrono::steady_clock::now();
  TradeoffResult out;
  const std::vector<TradeoffMargin> margins = TradeoffMargins(c);
  if (margins.empty()) return out;
  out.falsify_budget = c.tradeoff.falsify_budget;
  // The same seed at every point and rate: they are compared on the same inputs.
  out.falsify_seed = DeriveSeed(c.seed, model::Fnv1a64("tradeoff"));
  out.threads = std::max(1, std::min(c.threads, static_cast<int>(margins.size())));
  out.points.resize(margins.size());
  std::atomic<size_t> next{0};
  std::mutex lock;
  size_t done = 0;
  std::exception_ptr error;
  auto worker = [&]() {
    for (;;) {
      const size_t i = next.fetch_add(1);
      if (i >= margins.size()) return;
      bool recalled = false;
      try {
        {
          std::lock_guard<std::mutex> g(lock);
          recalled = hooks.recall && hooks.recall(i, &out.points[i]);
        }
        if (recalled && out.points[i].margin.margin != margins[i].margin)
          throw std::runtime_error("the journal's trade-off point " + std::to_string(i) +
                                   " has another margin than the config's");
        if (!recalled) out.points[i] = RunPoint(c, setup, margins[i], out.falsify_seed);
      } catch (...) {
        std::lock_guard<std::mutex> g(lock);
        if (!error) error = std::current_exception();
        continue;
      }
      std::lock_guard<std::mutex> g(lock);
      ++done;
      if (!recalled && hooks.record) hooks.record(i, out.points[i]);
      if (hooks.on_point)
        hooks.on_point(PointLine(out.points[i], done, margins.size()) +
                       (recalled ? " [from the journal]" : ""));
    }
  };
  if (out.threads == 1) {
    worker();
  } else {
    std::vector<std::thread> pool;
    for (int t = 0; t < out.threads; ++t) pool.emplace_back(worker);
    for (auto& t : pool) t.join();
  }
  if (error) std::rethrow_exception(error);
  out.wall_s = Seconds(start);
  return out;
}

}  // namespace apverify::analysis
