#pragma once
/// @file
/// A certified lower bound of d* (eq. 5) over a run's whole horizon [0, T],
/// not only at its control ticks (docs/distance_bound.md: the derivation and
/// its assumptions A0-A6). Over each interval between two ticks, d* can fall
/// no faster than the largest speed at which a point of one collision body
/// of a pair can move relative to the other: the joint speeds over the
/// interval (bounded from the integrator's states at both ends and the
/// accelerations) times each body's reach from each joint axis (from its
/// pieces' bounding spheres). Where the bound falls to <= 0 while the
/// samples are positive, the interval is refined along the re-integrated
/// trajectory (TrajectoryResampler), with more and more samples, until the
/// bound is positive, a sample with d* <= 0 is found (a violation) or the
/// config's budget is spent (inconclusive, said so).

#include <cmath>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "analysis/certification/invariants.h"
#include "analysis/falsification/trajectory_resampler.h"
#include "analysis/simulation/simulator.h"
#include "model/robot_model.h"

namespace apverify::analysis {

/// What the bound shows of a run.
enum class DistanceBoundStatus {
  kNotComputed,   ///< no interval (one tick) or continuous control not bounded
  kPositive,      ///< d* >= bound > 0 over [0, T]
  kInconclusive,  ///< every sample positive, the bound <= 0 somewhere after the budget
  kViolation,     ///< a sample (a tick or a refined one) with d* <= 0
};
/// "not computed", "positive", "inconclusive", "violation".
const char* ToString(DistanceBoundStatus s);
/// False (and *s untouched) for an unknown name.
bool ParseDistanceBoundStatus(const std::string& name, DistanceBoundStatus* s);

/// The bound of one run.
struct DistanceBoundResult {
  DistanceBoundStatus status{DistanceBoundStatus::kNotComputed};
  double bound{NAN};         ///< [m] d* >= bound over [0, T], after the refinement
  double bound_ticks{NAN};   ///< [m] the same from the ticks alone (before it)
  double time_of_bound{NAN};  ///< [s] start of the interval that sets `bound`
  double sampled_min{INFINITY};  ///< [m] smallest d* sampled (ticks and refined samples)
  double time_of_sampled_min{NAN};
  Eigen::VectorXd q_at_sampled_min;
  long intervals{0};               ///< between consecutive ticks
  long refined_intervals{0};       ///< whose tick bound was <= 0 and were refined
  long inconclusive_intervals{0};  ///< bound still <= 0, samples positive
  long samples{0};                 ///< new d* samples the refinement spent
  double inconclusive_from{NAN}, inconclusive_to{NAN};  ///< [s] the first inconclusive interval
  double violation_time{NAN};      ///< [s] of the first sample with d* <= 0
  /// [m] the largest gap between the re-integrated and the recorded state at
  /// the end of a refined interval, as a displacement of a collision point
  /// (taken off that interval's refined bound, A5).
  double max_reintegration_gap{0};
  long non_finite_ticks{0};        ///< ticks whose d* or state was not finite: no bound there
  /// Intervals between ticks whose bound rests on the verified
  /// acceleration bound only (proved: q shown to stay in the joint box, T
  /// below the bound's energy), and those where it rests on assumption A3 in
  /// some (sub-)interval.
  long proven_intervals{0}, assumed_intervals{0};
  /// Assumption A3 checked where it is used: in every (sub-)interval of an
  /// assumed interval, |qddot_j| at its midpoint on the re-integrated
  /// trajectory against that (sub-)interval's own bound A_j: (dof, sample)
  /// checks, and breaches.
  long a3_checks{0}, a3_breaches{0};
};

/// Fed a run's ticks in order (RunWatch, tests), it bounds d* between them.
/// Allocates only while a refinement runs.
class ContinuousDistanceBound {
 public:
  /// `held`: the command is held between the ticks (sampled control); a
  /// continuous-control run is not bounded (status kNotComputed).
  ContinuousDistanceBound(const model::RobotModel& model, const DistanceBoundOptions& options,
                          bool held = true);
  ~ContinuousDistanceBound();
  /// One tick: t, q, qdot, f_applied and diag.d_star of the row.
  void Observe(const TraceRow& row);
  void Observe(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& qdot,
               const Eigen::VectorXd& f_applied, double d_star);
  DistanceBoundResult Finish() const;

  /// The reach [m] of body `body`'s collision pieces from dof `dof`'s axis
  /// at q (revolute: the largest distance of a bounding sphere's point from
  /// the axis; prismatic: 1, the speed per unit of qdot); 0 if the dof does
  /// not move the body. For tests: |column dof of a point's Jacobian| <= it.
  double CalcReach(const Eigen::VectorXd& q, int body, int dof);
  /// G_j [m per rad or per m] at q: how fast any collision pair's distance
  /// can change with dof j alone, the largest over the pairs of the reach
  /// from j's axis of the pair's body that j moves without the other (a dof
  /// that moves both bodies moves them rigidly: 0). So |d d_AB / d q_j| <=
  /// G_j for every pair, and V_A of eq. 14 changes with q_j at most at
  /// alpha G_j, whichever pair is closest. Allocates nothing.
  void CalcDistanceRates(const Eigen::VectorXd& q, Eigen::VectorXd* G);

 private:
  struct Sample;
  void Kinematics(Sample* s);
  double IntervalBound(const Sample& a, const Sample& b);
  // W_ from A_ over an interval of h [s] (speeds at both ends, A3).
  void SpeedBounds(const Sample& a, const Sample& b, double h);
  // A_ = the verified acceleration bound over [a, a + h], if its premises
  // are shown from a alone: the kinetic energy's rise keeps T below the
  // bound's energy, and the joints cannot reach a limit (first exit: up to
  // the first time either failed, both bounds hold, so neither fails).
  bool ProvenAccelerations(const Sample& a, double h);
  // A_ = A0_ plus the end stops' accelerations at the speeds W_ (A3');
  // false if no stop can be reached (A_ left alone).
  bool StopAccelerations(const Sample& a, const Sample& b, double h);
  // The interval's bound after refining it; *violation: a sample with d* <= 0.
  double Refine(const Sample& a, const Sample& b, double tick_bound, bool* violation);
  void NoteSample(double d, const Eigen::VectorXd& q, double t);

  const model::RobotModel& model_;
  DistanceBoundOptions options_;
  bool held_;
  std::unique_ptr<model::ModelData> data_;
  TrajectoryResampler resampler_;
  int n_;
  // Per body: the dofs from the root down (chain_), its pieces' bounding
  // spheres in the body frame; per collision pair: the dofs that move one
  // body and not the other (the shared ones move both rigidly: no change of
  // their distance).
  std::vector<std::vector<int>> chain_;
  std::vector<int> chain_offset_;  // into Sample::reach, per body
  std::vector<std::vector<std::pair<Eigen::Vector3d, double>>> spheres_;
  std::vector<int> sphere_offset_;  // into Sample::centers, per body
  struct Pair {
    int a{-1}, b{-1};
    std::vector<int> only_a, only_b;  // chain positions (indices into chain_[a], chain_[b])
  };
  std::vector<Pair> pairs_;
  std::vector<Eigen::Vector3d> axis_child_;  // per dof, in its child body's frame
  std::vector<Eigen::Vector3d> axis_W_, origin_W_;  // per dof at the sample in hand
  std::function<std::unique_ptr<Sample>()> make_sample_;
  std::unique_ptr<Sample> rates_;  // CalcDistanceRates' kinematics
  std::unique_ptr<Sample> prev_, cur_;
  std::vector<std::unique_ptr<Sample>> pool_;  // the refinement's samples
  Eigen::VectorXd W_, W_prev_, A_, A0_, zero_;
  std::vector<double> rmax_;  // per body and chain position, one interval
  bool last_assumed_{false};  // IntervalBound's last call used A3
  // The (sub-)intervals of the tick interval in hand that used A3, with the
  // bound A_ each assumed: checked at their midpoints.
  struct Assumed {
    double t0, t1;
    Eigen::VectorXd A;
  };
  std::vector<Assumed> assumed_, level_assumed_;
  void CheckA3(const Sample& a, const Sample& b);
  Eigen::MatrixXd M_, M_inv_, M_a_;
  Eigen::LLT<Eigen::MatrixXd> llt_;
  bool m_inv_valid_{false};  // M_inv_ is M^-1 at the current interval's start
  bool have_prev_{false};
  DistanceBoundResult r_;
  double bound_{INFINITY}, bound_ticks_{INFINITY};
};

}  // namespace apverify::analysis
