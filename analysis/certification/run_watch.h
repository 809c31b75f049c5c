#pragma once
// Internal to the certification engine: a run watched tick by tick (the
// invariants, d* dense in time, a thinned path in the d*-E_A plane) and the
// evidence it gives.
#include <functional>
#include <string>
#include <vector>

#include "analysis/certification/distance_bound.h"
#include "analysis/certification/energy_error.h"
#include "analysis/certification/evidence.h"
#include "analysis/certification/invariants.h"
#include "analysis/falsification/robustness.h"
#include "analysis/simulation/simulator.h"

namespace apverify::analysis::internal {

/// Watches a run: the invariants, d* refined between the ticks around each
/// of its local minima below d0 (RefinedDistance, as the falsifier's
/// robustness), the continuous-time bound of d* (ContinuousDistanceBound),
/// a thinned (d*, E_A) path, progress.
class RunWatch {
 public:
  using Progress = std::function<void(const std::string& label, double t, double duration,
                                      double d_star, double E_A)>;
  RunWatch(Method method, const SafetyParams& params, const InvariantTolerances& tol,
           std::string label, double duration, const model::RobotModel& model,
           Progress progress);
  void Observe(const TraceRow& row);

  InvariantMonitor monitor;
  RefinedDistance distance;
  ContinuousDistanceBound bound;  ///< d* bounded between the ticks
  EnergyErrorBound energy_error;  ///< the dissipation check's tolerance per period
  std::vector<double> path_d, path_E;

 private:
  bool energy_law_;
  std::string label_;
  double duration_;
  Progress progress_;
  long ticks_{0}, last_tenth_{-1};
};

/// The evidence of a watched run.
RunEvidence MakeRun(const std::string& group, const std::string& name, const Scenario& s,
                    const SimulationResult& r, RunWatch& watch, const model::RobotModel& model,
                    const InvariantTolerances& tol, bool counts);

/// The continuous-time bound of a run in a few words ("0.1234 m", "inconclusive", ...).
std::string BoundText(const RunEvidence& r);
/// One line of the log for a run.
std::string RunLine(const RunEvidence& r);

}  // namespace apverify::analysis::internal
