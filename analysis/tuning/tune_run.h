#pragma once
/// @file
/// One tuning run (`apverify tune`): the reachability data sampled, the
/// metrics with the start parameters, the Ceres fit, a sweep of the main
/// metric against the main parameter, the metrics with the fitted
/// parameters, a falsification of the fitted parameters and, if the config
/// asks for it, the trade-off between reach and energy margin. It writes
/// nothing: reports/tune_outputs.h writes what it found.

#include <functional>
#include <string>
#include <vector>

#include "analysis/falsification/search.h"
#include "analysis/simulation/scenario.h"
#include "analysis/tuning/fit.h"
#include "analysis/tuning/reachability.h"
#include "analysis/tuning/tradeoff.h"
#include "analysis/tuning/tune_config.h"

namespace apverify::analysis {

/// One point of the sweep of the main metric against the main parameter.
struct SweepPoint {
  double value{0};       ///< of the swept parameter
  bool feasible{false};  ///< the preconditions let the parameter take it
  double metric{NAN}, smooth{NAN};  ///< the hard metric and its surrogate (if feasible)
};

struct TuneRunResult {
  ReachabilityMetrics before, after;  ///< with the start and the fitted parameters
  TuneResult fit;
  long fit_simulations{0}, fit_cache_hits{0};  ///< of the fit alone
  long simulations{0}, cache_hits{0};          ///< of the whole run
  double simulation_cpu_s{0};
  size_t voxels{0};                            ///< occupied by the static samples
  StaticSamples statics;                       ///< (a)'s samples, for the reach pictures
  std::vector<std::vector<PathSample>> paths;  ///< (b)'s reference paths
  Metric main_metric{Metric::kPositionAccess};
  std::vector<SweepPoint> sweep;
  Scenario falsify_scenario;                   ///< the falsification's, with the fitted parameters
  FalsifierResult falsification;
  bool held{false};                            ///< no violation with the fitted parameters
  TradeoffResult tradeoff;                     ///< empty without a tradeoff block
  double setup_s{0}, fit_s{0}, falsify_s{0}, tradeoff_s{0}, total_s{0};  ///< wall time [s]
};

struct TuneRunHooks {
  std::function<void(const std::string& line)> on_stage;  ///< may be empty
  /// Resume: fills the main stage's fields (before, fit, fit_s, its counts,
  /// after, sweep, falsification, falsify_s, simulations, cache_hits,
  /// simulation_cpu_s) from a journal; false: compute them.
  std::function<bool(TuneRunResult* result)> recall_main;
  /// The main stage done (those fields set): the journal's record.
  std::function<void(const TuneRunResult& result)> record_main;
  /// The trade-off's points (TradeoffHooks::recall and record).
  std::function<bool(size_t index, TradeoffPoint* point)> recall_point;
  std::function<void(size_t index, const TradeoffPoint& point)> record_point;
};

TuneRunResult RunTuning(const TuneConfig& config, const TuneRunHooks& hooks = {});

}  // namespace apverify::analysis
