#pragma once
/// @file
/// The figures of a tuning run, drawn with the gnuplot driver of plots.h:
/// the reach map (the tracked point's reachable voxels before and after the
/// fit, side and top views), the speed budget along the reference paths over
/// time, the sweep of the main metric, and the trade-off curve.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "analysis/tuning/tune_config.h"
#include "analysis/tuning/tune_run.h"

namespace apverify::reports {

/// How the reach map colours a column of voxels (the voxels a view projects
/// onto one cell), in this priority: a column where the fit gained (lost)
/// a voxel, else one with a voxel that is not reachable (the region the
/// safety module closes statically), else one whose voxels are all reachable.
enum class ReachCell { kReachable, kRestricted, kGained, kLost };

/// One cell of a view: the voxels' centres projected onto two world axes.
struct ReachColumn {
  double a{0}, b{0};        ///< the cell's centre on the view's axes [m]
  int voxels{0};            ///< occupied voxels in the column
  int reachable_before{0}, reachable_after{0};
  int gained{0}, lost{0};   ///< reachable after only / before only
  /// The class with the start parameters (kReachable or kRestricted), or
  /// with the fit (any class).
  ReachCell Cell(bool after) const;
};

/// The voxels (centres `center`, edge `voxel`) projected onto the world axes
/// `axis_a`, `axis_b` (0 x, 1 y, 2 z): one column per occupied cell of the
/// view, ordered by (a, b), with the counts of `before`, `after`
/// (ReachableVoxels of each parameter set, one flag per voxel).
std::vector<ReachColumn> ProjectReach(const std::vector<Eigen::Vector3d>& center, double voxel,
                                      const std::vector<bool>& before,
                                      const std::vector<bool>& after, int axis_a, int axis_b);

/// Header lines of a figure's data file (config, seed, version).
std::vector<std::string> TuneFigureHeader(const analysis::TuneConfig& config,
                                          const std::string& config_file);

/// DIR/reach_map.png: side (x-z) and top (x-y) views of the tracked point's
/// reachable voxels with the start parameters and with the fit.
/// Returns the file name ("reach_map.png").
std::string PlotReachMap(const analysis::TuneConfig& config, const std::string& config_file,
                         const analysis::TuneRunResult& result, const std::string& dir);
/// DIR/speed_budget.png: E_A,trans - V_A(d*(t)) for both parameter sets
/// against the task's kinetic energy T(t), one panel per reference path.
/// Returns "" if the config has no paths.
std::string PlotSpeedBudget(const analysis::TuneConfig& config, const std::string& config_file,
                            const analysis::TuneRunResult& result, const std::string& dir);
/// DIR/sweep_PARAM.png: the main metric against the main parameter.
/// Returns "" if no point of the sweep was feasible.
std::string PlotSweep(const analysis::TuneConfig& config, const std::string& config_file,
                      const analysis::TuneRunResult& result, const std::string& dir);
/// DIR/tradeoff.png: reach against margin and against the best rho, the
/// chosen point and the points with a violation marked. Returns "" without
/// a trade-off.
std::string PlotTradeoff(const analysis::TuneConfig& config, const std::string& config_file,
                         const analysis::TuneRunResult& result, const std::string& dir);

}  // namespace apverify::reports
