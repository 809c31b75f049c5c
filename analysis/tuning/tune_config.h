#pragma once
/// @file
/// The tune config (YAML): the base scenario, the picked parameters and their
/// boxes, the objectives, the reachability data and the follow-up
/// falsification.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "analysis/falsification/options.h"
#include "analysis/simulation/scenario.h"
#include "analysis/tuning/fit.h"
#include "analysis/tuning/reachability.h"

namespace apverify::analysis {

/// The follow-up falsification run.
struct TuneFalsifySpec {
  std::string scenario_path;  ///< scenario file the fitted parameters are tried on
  Scenario scenario;          ///< loaded
  FalsifierOptions options;   ///< budget, optimizer, search space; seed from the master
};

/// The trade-off between reach and the energy margin (`tradeoff:`).
struct TradeoffSpec {
  /// [J] the energy margins V_c_hat - E_A,max to fit at, > 0, strictly
  /// descending; empty: no trade-off.
  std::vector<double> margins;
  /// Simulations of each point's falsification and of each run at each of
  /// its rates.
  long falsify_budget{20};
  /// [Hz] control rates searched at each point (the scenario's own added),
  /// strictly ascending: certify's rate search at each (SearchAtRate).
  std::vector<double> rates;
  int rate_runs{2};           ///< independent runs per rate, 1 to 64
};

/// A loaded tune config.
struct TuneConfig {
  std::string path;
  std::string name;
  uint64_t seed{1};                  ///< master seed: every seed derives from it
  std::string base_path;             ///< base scenario file
  Scenario base;                     ///< its robot, start parameters and the output's template
  TuningProblem problem;
  // (a)
  int samples{2000};
  double voxel{0.25};                ///< [m]
  int body{-1};                      ///< shovel body (default: the base controller's)
  Eigen::Vector3d point{Eigen::Vector3d::Zero()};
  // (b), (c), (d)
  std::vector<std::string> path_files;
  std::vector<Scenario> paths;
  std::vector<ReachTarget> targets;
  std::vector<LagCase> lags;
  SmoothingWidths widths;
  double max_wall_s{60};
  /// The plant of the tuning's own simulations (reference paths, targets,
  /// lag cases): eigen-rk-merson (default) or eigen-rk4, the fast plant, or
  /// "scenario" (each scenario's integrator). The falsification keeps its
  /// scenario's.
  std::optional<IntegratorType> plant{IntegratorType::kEigenRkMerson};
  int threads{1};                    ///< for the simulations of one evaluation
  // the plot
  TunedParam plot_param{TunedParam::kEATrans};
  int plot_points{7};
  TuneFalsifySpec falsify;
  TradeoffSpec tradeoff;
};

/// Reads and validates a tune config; every problem at once, each naming
/// file:line:col, the key, the value and the rule (the scenarios it names are
/// loaded and their problems listed too).
/// @throws model::InputError.
TuneConfig LoadTuneConfig(const std::string& path);
TuneConfig ParseTuneConfig(const std::string& path, const std::string& text);

/// "eigen-rk-merson", "eigen-rk4" or "scenario" (no override).
std::string PlantName(const std::optional<IntegratorType>& plant);

/// Builds the metrics' data of a config: samples configurations (seeded by
/// DeriveSeed(seed, 0)) and runs the reference paths without a safety module.
ReachabilitySetup BuildReachabilitySetup(const TuneConfig& config);

}  // namespace apverify::analysis
