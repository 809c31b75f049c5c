#pragma once
/// @file
/// Workspace-reachability metrics of AP+ parameters (paper sec. 3.6: the
/// robot may take any path along which d* > d_end and V_A < E_A,trans,
/// slowly enough). Four metrics, each as a hard figure (a count or a time)
/// and a smooth surrogate of it (counts become sums of logistic steps of the
/// margins) so that a least-squares solver gets gradients:
///  (a) static accessibility: the fraction of seeded random configurations,
///      and of the shovel positions they reach (voxels of the workspace),
///      with d* > d_end and V_A(q) < E_A,trans;
///  (b) speed budget: the fraction of the samples of reference paths (the
///      nominal controller's own run, no safety module) at which the kinetic
///      energy left, E_A,trans - V_A(q), covers what the task speed needs,
///      T = 1/2 qdot^T M qdot;
///  (c) dynamic reachability: the fraction of target points the nominal
///      controller reaches under AP+ within the run's time and a tolerance;
///  (d) tracking lag: the time the tracked point stays farther than a
///      tolerance from its reference under AP+ (the "sticky" behaviour near
///      obstacles).
/// (a) and (b) are closed-form in the parameters once the samples are drawn;
/// (c) and (d) simulate.

#include <cmath>
#include <cstdint>
#include <map>
#include <optional>
#include <utility>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "analysis/safety/safety_params.h"
#include "analysis/simulation/scenario.h"
#include "model/robot_model.h"

namespace apverify::analysis {

/// The metrics, by name: "config_access", "position_access", "speed_budget",
/// "dynamic_reach", "tracking_lag".
enum class Metric { kConfigAccess, kPositionAccess, kSpeedBudget, kDynamicReach, kTrackingLag };
constexpr int kNumMetrics = 5;
const char* ToString(Metric metric);
/// False (and *metric untouched) for an unknown name.
bool ParseMetric(const std::string& name, Metric* metric);
/// Whether evaluating the metric runs simulations ((c) and (d)).
bool IsSimulated(Metric metric);

/// Logistic step 1 / (1 + exp(-x / width)): the smooth surrogate of [x > 0].
double SmoothStep(double x, double width);

/// The distance below which AP+ restricts the robot statically: d* > d_end
/// and V_A = max(0, alpha (d0 - d*)) < E_A,trans (eq. 14) hold together iff
/// d* > max(d_end, d0 - E_A,trans / alpha) [m].
double RequiredDistance(const ApPlusParams& p);

/// The smooth surrogate of RequiredDistance: the softplus maximum
/// a + w ln(1 + exp((b - a) / w)) of a = d_end and b = d0 - E_A,trans / alpha
/// with temperature w = `width` [m] (>= the hard maximum, within w ln 2 of it),
/// so that E_A,trans keeps a gradient where d_end takes over.
double SmoothRequiredDistance(const ApPlusParams& p, double width);

/// (a)'s samples, independent of the parameters.
struct StaticSamples {
  std::vector<double> d_star;            ///< d* of each configuration [m]
  std::vector<double> voxel_max_d_star;  ///< per occupied voxel, the largest d* of its
                                         ///< configurations [m]
  /// Per occupied voxel (voxel_max_d_star's order), its centre in world [m]:
  /// the cube [c - voxel/2, c + voxel/2)^3 held the tracked point.
  std::vector<Eigen::Vector3d> voxel_center;
  double voxel_size{0};                  ///< [m]
};

/// Per occupied voxel, whether the tracked point is reachable there
/// statically with `params`: the voxel's largest d* exceeds
/// RequiredDistance(params) (what (a)'s position_access counts).
std::vector<bool> ReachableVoxels(const StaticSamples& samples, const ApPlusParams& params);

/// Draws `samples` configurations uniformly within the joint limits (seeded
/// by `seed`), computes d* (fast tier) and the world position of the point
/// p_B on `body` (the shovel's), and bins the positions into cubes of edge
/// `voxel` [m]. @throws std::invalid_argument for samples < 1, voxel <= 0 or
/// a body that is not the model's.
StaticSamples SampleConfigurations(const model::RobotModel& model, int body,
                                   const Eigen::Vector3d& p_B, int samples, double voxel,
                                   uint64_t seed);

/// One sample of a reference path: what the task needs there.
struct PathSample {
  double d_star{0};  ///< [m]
  double T{0};       ///< kinetic energy of the task's speed [J]
  double t{0};       ///< time along the path [s]
};

/// The path of a scenario's nominal controller with no safety module,
/// sampled at the scenario's trace rate (the scenario's method is ignored).
std::vector<PathSample> SampleReferencePath(const Scenario& scenario, double max_wall_s = 0);

/// (c) A target point: the scenario's controller must bring its tracked point
/// within `tolerance` of the reference at the end of the run.
struct ReachTarget {
  std::string name;
  Scenario scenario;     ///< its method and parameters are replaced by AP+ and the candidate
  double tolerance{0.05};  ///< [m]
};

/// (d) A run in which the reference passes an obstacle.
struct LagCase {
  std::string name;
  Scenario scenario;
  double tolerance{0.05};  ///< tracking errors above this count as lag [m]
};

/// Widths of the logistic steps.
struct SmoothingWidths {
  double distance{0.02};  ///< [m], (a)
  double energy{200};     ///< [J], (b)
  double error{0.25};     ///< fraction of each tolerance, (c) and (d)
};

/// Everything the metrics are computed from.
struct ReachabilitySetup {
  StaticSamples statics;
  std::vector<std::vector<PathSample>> paths;
  std::vector<ReachTarget> targets;
  std::vector<LagCase> lags;
  SmoothingWidths widths;
  double max_wall_s{60};  ///< per simulation [s]
  /// Threads for the simulations of one evaluation (>= 1); the figures do not
  /// depend on it (every run builds its own model and data, and the results
  /// are reduced in a fixed order).
  int threads{1};
};

/// The scenario on another plant: `type` one of the integrator types of
/// IntegratorSpec (its accuracy and max_step kept). A scenario with
/// continuous control (control_rate 0) stays on its own (Simbody) plant,
/// which is the only one that supports it; "" keeps the scenario's.
Scenario OnPlant(const Scenario& scenario, const std::optional<IntegratorType>& type);

/// The figures of one parameter set; a metric without data is NaN.
struct ReachabilityMetrics {
  double hard[kNumMetrics];    ///< the counts' fractions, lag in [s]
  double smooth[kNumMetrics];  ///< the surrogates
  double min_speed_scale{NAN};  ///< (b): min over path samples of sqrt((E_A,trans - V_A)_+ / T)
  int simulations{0};
  int failed_simulations{0};   ///< runs that did not complete (count as missed / lagging)
  ReachabilityMetrics();
  double Hard(Metric m) const { return hard[static_cast<int>(m)]; }
  double Smooth(Metric m) const { return smooth[static_cast<int>(m)]; }
};

/// Computes the metrics in `which` (all if empty) for AP+ with `params`
/// (the simulations in setup.threads threads, nothing cached).
ReachabilityMetrics EvaluateReachability(const ReachabilitySetup& setup,
                                         const ApPlusParams& params,
                                         const std::vector<Metric>& which = {});

/// One evaluation of a batch: the metrics `which` (all if empty) at `params`.
struct MetricRequest {
  ApPlusParams params;
  std::vector<Metric> which;
};

/// Evaluates batches of parameter sets (a finite-difference stencil, a
/// sweep): every simulation the batch needs ((c) one run per target, (d) one
/// per lag case, per distinct parameter set) runs once, in `setup.threads`
/// threads, and is cached by the exact bits of the parameters, so a point
/// seen before (Ceres evaluates each accepted point twice; stencil points
/// that coincide) costs nothing. The figures are those of
/// EvaluateReachability, bit for bit, whatever the thread count.
class ReachabilityEvaluator {
 public:
  explicit ReachabilityEvaluator(ReachabilitySetup setup);
  const ReachabilitySetup& setup() const { return setup_; }
  std::vector<ReachabilityMetrics> Evaluate(const std::vector<MetricRequest>& requests);
  ReachabilityMetrics Evaluate(const ApPlusParams& params, const std::vector<Metric>& which = {});
  long simulations_run() const { return simulations_run_; }  ///< distinct runs so far
  long cache_hits() const { return cache_hits_; }            ///< runs taken from the cache
  double simulation_cpu_s() const { return simulation_s_; }  ///< summed wall time of the runs

  /// The outcome of one run: what (c) and (d) read.
  struct RunOutcome {
    bool completed{false};
    double final_error{NAN};          ///< (c) [m]
    double lag_hard{0}, lag_smooth{0};  ///< (d) [s]
  };

 private:
  ReachabilitySetup setup_;
  std::map<std::pair<int, std::vector<double>>, RunOutcome> cache_;  // (run, params) -> outcome
  long simulations_run_{0}, cache_hits_{0};
  double simulation_s_{0};
};

}  // namespace apverify::analysis
