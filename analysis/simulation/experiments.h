#pragma once
/// @file
/// The three comparison experiments of AP against AP+ on the built-in M545
/// (the method's original evaluation): each is a shipped scenario
/// (analysis/scenarios/exp*_*.yaml) with the same task-space PD controller,
/// run once with AP and once with AP+, both with the default (Table 1)
/// parameters. This file defines the experiments, runs them and derives the
/// metrics the comparison rests on.
///
/// Definitions used throughout:
///  - Shovel extension x_S [m]: the coordinate of the tracked shovel point
///    along the cabin's x axis (the horizontal axis in the boom's plane of
///    motion, pointing where the excavator faces). The arm's joints after the
///    cabin turn all rotate about axes normal to the boom's plane, so the
///    tracked point always lies in that plane, at the lateral offset b from
///    the slewing axis; then x_S = sqrt(r^2 - b^2), where r is the point's
///    horizontal distance from the slewing axis. The same formula applied to
///    the reference point gives x_S,ref: the extension the reference asks
///    for, whatever the cabin angle (for the tracked point the formula equals
///    its cabin-frame x coordinate at the current cabin angle exactly).
///  - Peak deflection [m]: max over the trace of |x_S(t) - x_S,ref(t)|, the
///    avoiding motion seen along the extension axis (the paper's Fig. 5
///    compares the methods' peaks of x_S). The 3-D distance |p - p_ref| is
///    reported separately as max/final tracking error.

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "analysis/simulation/scenario.h"
#include "analysis/simulation/simulator.h"

namespace apverify::analysis {

/// What the lower plot of an experiment's figure shows.
enum class ExperimentPlot {
  kDistance,   ///< d*(t) (Fig. 3)
  kExtension,  ///< x_S(t) with its reference (Figs. 4, 5)
};

/// An axis-aligned box in the world frame [m].
struct WorldBox {
  Eigen::Vector3d lower{Eigen::Vector3d::Zero()};
  Eigen::Vector3d upper{Eigen::Vector3d::Zero()};
  bool Contains(const Eigen::Vector3d& p) const {
    return (p.array() >= lower.array()).all() && (p.array() <= upper.array()).all();
  }
};

/// One experiment: the scenario, what is plotted, what is checked.
struct ExperimentSpec {
  int number{0};               ///< 1, 2 or 3
  std::string key;             ///< "exp1", "exp2", "exp3" (summary.json keys)
  std::string title;           ///< e.g. "driving with full force into a collision"
  std::string scenario_file;   ///< file name in the scenario folder
  std::string plotted_dof;     ///< degree of freedom of the upper plot (a dof name)
  std::string plotted_label;   ///< its label, e.g. "boom joint torque"
  std::string paper_quantity;  ///< what the paper plots there, e.g. "boom cylinder force F_B"
  ExperimentPlot lower_plot{ExperimentPlot::kDistance};
  std::string figure;          ///< the paper's figure it reproduces: "fig3", ...
  /// Experiment 2: the passage between the front legs (chassis front face to
  /// the wheel hubs in x, inside the leg mounts in y, below the mounts in z).
  bool has_passage{false};
  WorldBox passage;
  /// The tracked point is "in the passage at the reference" if it is inside
  /// `passage` and within this distance of its reference [m].
  double passage_tolerance{0.05};
  /// A run "resumed tracking" if its final tracking error is below this [m].
  double resume_tolerance{0.05};
};

/// The three experiments, in order.
const std::vector<ExperimentSpec>& ExperimentSpecs();
/// The experiment numbered 1, 2 or 3. @throws std::invalid_argument otherwise.
const ExperimentSpec& FindExperiment(int number);

/// The metrics of one run (one method on one experiment).
struct ExperimentMetrics {
  double min_distance{NAN};          ///< smallest d* over the control ticks [m]
  double final_distance{NAN};        ///< d* at the end [m]
  double max_energy{NAN};            ///< largest E_A over the ticks [J] (the method's own V_A)
  bool collided{false};              ///< d* <= 0 at some tick
  double first_contact_time{NAN};    ///< first trace time with d* <= 0 [s]; NaN if none
  double max_tracking_error{NAN};    ///< max |p - p_ref| [m]
  double final_tracking_error{NAN};  ///< |p - p_ref| at the end [m]
  double peak_deflection{NAN};       ///< max |x_S - x_S,ref| [m] (see the file comment)
  double final_x_s{NAN};             ///< x_S at the end [m]
  double final_x_s_ref{NAN};         ///< x_S,ref at the end [m]
  double min_x_s{NAN};               ///< smallest x_S over the trace [m]
  /// First trace time at which the applied torque of the plotted joint lifts
  /// (exceeds the gravity compensation g of that joint) while the nominal
  /// command pushes down (f_o < g): the module "pulls the shovel back"
  /// against the operator [s]; NaN if never. Meaningful for experiment 1.
  double pull_back_time{NAN};
  bool saturated{false};             ///< the actuators saturated at some tick
  bool completed{false};             ///< the simulation reached its end time
  bool final_in_passage{false};      ///< ends inside the passage within tolerance
  bool entered_passage{false};       ///< inside the passage box at some time
  bool resumed_tracking{false};      ///< final tracking error < resume_tolerance
};

/// One run with its per-row derived series (aligned with result.trace).
struct ExperimentRun {
  Method method{Method::kApPlus};
  Scenario scenario;               ///< as run (method and parameters set)
  SimulationResult result;
  ExperimentMetrics metrics;
  std::vector<double> x_s;         ///< x_S per trace row [m]
  std::vector<double> x_s_ref;     ///< x_S,ref per trace row [m]
  std::vector<double> g_plotted;   ///< gravity compensation of the plotted dof per row
};

/// An experiment's two runs.
struct ExperimentResult {
  ExperimentSpec spec;
  int plotted_dof_index{-1};       ///< index of spec.plotted_dof among the dofs
  std::vector<std::string> dof_names;
  ExperimentRun ap, ap_plus;
};

/// Options of RunExperiment.
struct ExperimentOptions {
  /// Replaces the scenario's duration if > 0 [s] (for quick checks; the
  /// shipped durations are what the published numbers come from).
  double duration{0};
  /// Wall-clock limit per run [s] (0: none), see SimulationOptions.
  double max_wall_s{0};
  /// Called after every control tick (progress), may be empty.
  std::function<void(Method, const TraceRow&)> on_tick;
  /// The parameters of both runs (AP reads .ap, AP+ .ap_plus): Table 1 by
  /// default, as the published comparison used.
  SafetyParams params;
};

/// Loads scenario_dir/spec.scenario_file and runs it with AP and with AP+,
/// both with options.params (Table 1 by default), whatever the file's method
/// says.
/// @throws model::InputError for an invalid scenario file,
///         std::invalid_argument if the plotted dof or the tracked point is
///         missing (the experiments need a task_pd controller).
ExperimentResult RunExperiment(const ExperimentSpec& spec, const std::string& scenario_dir,
                               const ExperimentOptions& options = {});

/// x_S of a world point [m] (see the file comment): `axis_xy` is where the
/// slewing axis pierces the horizontal plane [m], `plane_offset` the
/// distance b of the boom's plane from it [m]. Points closer to the axis than
/// b get x_S = 0.
double ShovelExtension(const Eigen::Vector3d& p_W, const Eigen::Vector2d& axis_xy,
                       double plane_offset);

/// The metrics of a finished run; x_s, x_s_ref and g_plotted as in
/// ExperimentRun (g_plotted may be empty: no pull-back time then).
ExperimentMetrics ComputeMetrics(const ExperimentSpec& spec, int plotted_dof_index,
                                 const SimulationResult& result, const std::vector<double>& x_s,
                                 const std::vector<double>& x_s_ref,
                                 const std::vector<double>& g_plotted);

/// A Markdown table of the runs: experiment, method, min d*, max E_A,
/// collided, max and final tracking error, peak deflection.
std::string ExperimentTableMarkdown(const std::vector<ExperimentResult>& results);

}  // namespace apverify::analysis
