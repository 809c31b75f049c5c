#pragma once
/// @file
/// The trade-off between reach and safety margin: the fit repeated for a
/// series of energy margins (V_c_hat - E_A,max, the precondition the fit
/// always ends on), each point's metrics, a falsification of its fitted
/// parameters with a fixed budget and seed (the same inputs at every point,
/// so their best rho compare), and the same falsification at a few control
/// rates. The points run in parallel (threads over the points); each point
/// is computed by one thread from its own seeds and the results are stored
/// in the points' order, so the result does not depend on the thread count.
/// It writes nothing: reports/tune_outputs.h writes what it found.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "analysis/falsification/search.h"
#include "analysis/tuning/fit.h"
#include "analysis/tuning/reachability.h"
#include "analysis/tuning/tune_config.h"

namespace apverify::analysis {

/// Where a margin of the trade-off comes from.
enum class MarginSource {
  kConfig,  ///< tradeoff.margins
  kChosen,  ///< constraints.energy_margin: the main fit's (also when listed)
};

struct TradeoffMargin {
  double margin{0};  ///< [J] E_A,max <= V_c_hat - margin
  MarginSource source{MarginSource::kConfig};
};

/// The margins of the trade-off, largest first: tradeoff.margins with the
/// config's energy_margin (the chosen point) among them, once. This is the
/// one place that decides them: a derived lower bound (the sampled-data
/// precondition at the config's control rate, issue 16 item 4) would drop
/// the listed margins below it and add itself as the smallest point here.
/// Empty if the config has no tradeoff block.
std::vector<TradeoffMargin> TradeoffMargins(const TuneConfig& config);

/// The rate search at one control rate of a point (SearchAtRate: its runs,
/// every violation replayed before it counts).
struct TradeoffRate {
  double rate{0};  ///< [Hz]
  bool falsified{false};   ///< a violation that replays
  bool unresolved{false};  ///< violations only that do not replay
  double best_rho{NAN};
  long simulations{0};
  int runs{0}, runs_planned{0};
  long budget{0};          ///< simulations per run
};

/// One point of the curve.
struct TradeoffPoint {
  TradeoffMargin margin;
  TuneResult fit;                  ///< the config's problem with this energy_margin
  ReachabilityMetrics metrics;     ///< every metric at the fitted parameters
  FalsifierResult falsification;   ///< at the falsification scenario's own rate
  /// tradeoff.rates and the scenario's own rate (whose entry is
  /// `falsification`), ascending.
  std::vector<TradeoffRate> rates;
  /// The slowest rate of the list at which, and at every faster rate of it,
  /// the search was clean (no violation, none unresolved; NaN: none), as
  /// certify's rate search reports it.
  double slowest_unfalsified_rate{NAN};
  /// The fastest rate of the list at which a violation was found (NaN: none).
  double fastest_violated_rate{NAN};
  /// [J] the sampled-data peak of the fit at the constraint's rate
  /// (TuningProblem::precondition_rate; NaN without the constraint).
  double precondition_peak{NAN};
  double wall_s{0};
  bool chosen() const { return margin.source == MarginSource::kChosen; }
};

/// The point's search boundary with its effort: "(F, S] Hz, R runs x N
/// simulations", "none violated from S Hz (...)" or "no clean rate".
std::string SearchBoundary(const TradeoffPoint& point);

struct TradeoffResult {
  std::vector<TradeoffPoint> points;  ///< TradeoffMargins' order (largest margin first)
  long falsify_budget{0};
  uint64_t falsify_seed{0};           ///< the same for every point and rate
  int threads{1};
  double wall_s{0};
};

struct TradeoffHooks {
  /// A line when a point is done (called under a lock, from the worker
  /// threads, in completion order); may be empty.
  std::function<void(const std::string& line)> on_point;
  /// Resume: point `index` as a journal holds it (false: compute it).
  /// Called from the worker threads, under the same lock as on_point.
  std::function<bool(size_t index, TradeoffPoint* point)> recall;
  /// Point `index` computed (under the lock): the journal's record.
  std::function<void(size_t index, const TradeoffPoint& point)> record;
};

/// Runs the trade-off of `config` (its tradeoff block) on the reachability
/// data `setup` (BuildReachabilitySetup's), in config.threads threads over
/// the points. Empty if the config has no tradeoff block.
TradeoffResult RunTradeoff(const TuneConfig& config, const ReachabilitySetup& setup,
                           const TradeoffHooks& hooks = {});

}  // namespace apverify::analysis
