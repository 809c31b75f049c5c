#pragma once
/// @file
/// The evidence of a certification (`apverify certify`, `apverify check`):
/// what was checked, how, with what result, and how to reproduce it. The
/// verdict is decided here; reports/evidence.h renders it as evidence.json,
/// junit.xml and report.html.

#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "analysis/certification/distance_bound.h"
#include "analysis/certification/invariants.h"
#include "analysis/bounds/sampled_data.h"
#include "analysis/falsification/options.h"
#include "analysis/falsification/robustness.h"
#include "analysis/safety/safety_params.h"
#include "analysis/simulation/scenario.h"

namespace apverify::analysis {

/// One closed-loop run and what it showed.
struct RunEvidence {
  std::string group;             ///< "scenario", "experiment" or "falsification"
  std::string name;              ///< e.g. "m545_task_pd", "exp1 ap+"
  std::string source;            ///< scenario file
  Method method{Method::kApPlus};
  /// False for runs that are only a comparison (AP in the experiments): they
  /// are reported but do not decide the verdict.
  bool counts{true};
  double duration{0}, control_rate{0};
  IntegratorType integrator{IntegratorType::kRkMerson};  ///< the plant's integrator
  double min_distance{NAN}, max_energy{NAN}, energy_bound{NAN};
  /// True if min_distance / the exact check include the refinement of d*
  /// between control ticks (dense in time), not only the ticks.
  bool refined{false};
  bool collided{false}, saturated{false}, completed{false};
  std::string failure;
  double wall_time_s{0};
  std::vector<InvariantResult> invariants;
  ExactDistanceCheck exact;      ///< d* at the run's closest approach
  std::vector<double> path_d, path_E;  ///< (d*, E_A) samples for the zone diagram
  // The continuous-time bound of d* (distance_bound.h, docs/distance_bound.md).
  /// What it shows: "positive" (d* >= distance_bound over [0, T]),
  /// "inconclusive", "violation" (a sample with d* <= 0) or "not computed".
  DistanceBoundStatus distance_bound_status{DistanceBoundStatus::kNotComputed};
  double distance_bound{NAN};        ///< [m] d* >= it over [0, T] (after the refinement)
  double distance_bound_ticks{NAN};  ///< [m] the same from the ticks alone
  double distance_bound_time{NAN};   ///< [s] start of the interval that sets it
  double sampled_min_distance{NAN};  ///< [m] smallest d* at the ticks and refined samples
  long bound_intervals{0};           ///< inter-tick intervals bounded
  long bound_refined_intervals{0};   ///< whose tick bound was <= 0, refined
  long bound_inconclusive_intervals{0};  ///< still <= 0 after the refinement's budget
  long bound_refine_samples{0};      ///< d* samples the refinement spent
  long bound_refine_budget{0};       ///< the config's distance_bound.refine_budget
  double bound_inconclusive_from{NAN}, bound_inconclusive_to{NAN};  ///< [s] the first such interval
  double bound_reintegration_gap{0};  ///< [m] largest landing gap of a re-integrated interval
  double bound_violation_time{NAN};   ///< [s] of the first sample with d* <= 0, NaN if none
  /// Intervals whose bound rests on the verified acceleration bound only,
  /// and those that rest on assumption A3 (docs/distance_bound.md) in some
  /// (sub-)interval; A3 checked in each of those: (dof, sample) checks and
  /// breaches of the (sub-)interval's own assumed bound.
  long bound_proven_intervals{0}, bound_assumed_intervals{0};
  long bound_a3_checks{0}, bound_a3_breaches{0};
  /// Assumption S4 (docs/sampled_data.md): periods from a tick above
  /// E_A,max, and the largest sum of their tolerances over consecutive ones
  /// [J] (added to the sampled-data peak at this run's rate).
  long periods_above_ceiling{0};
  double dissipation_accumulated{0};
};

/// One falsification run.
struct FalsificationEvidence {
  std::string scenario;          ///< name
  std::string source;            ///< file
  Optimizer optimizer{Optimizer::kRandom};
  int run{0};
  uint64_t seed{0};
  long budget{0};
  double duration{0};
  bool falsified{false};
  long simulations{0};
  double best_rho{NAN}, energy_margin{NAN}, distance_margin{NAN}, min_distance{NAN};
  Violation classification{Violation::kNone};
  long uniform_samples{0}, uniform_violations{0};
  double violation_probability_upper{NAN};  ///< Clopper-Pearson 95%
  long numerical_failures{0};
  double wall_time_s{0};
  std::string counterexample_file;  ///< relative to the output folder; empty if none
  std::string replay_command;
  /// A violation of the search that its replay (finer, and on the other
  /// plant) did not reproduce: both rhos and why; no file written, the run
  /// unresolved. Empty otherwise.
  std::string disagreement;
};

/// One control rate of the search: independent runs of the rate search
/// (analysis/certification/rate_search.h), in order, up to the first whose
/// violation replays.
struct RateEvidence {
  double rate{0};                ///< [Hz]
  bool probe{false};             ///< a bisection probe (not a rate of the config's sweep)
  /// The self-check: the slowest clean rate searched again with fresh seeds
  /// and twice the runs.
  bool self_check{false};
  bool from_falsification{false};  ///< the falsification stage's result at the scenarios' rate
  int runs{0};                   ///< runs counted (up to the deciding one)
  int runs_planned{0};
  long budget{0};                ///< simulations per run
  long simulations{0};
  bool falsified{false};         ///< a violation that replays
  double best_rho{NAN};
  Violation classification{Violation::kNone};
  long uniform_samples{0};       ///< uniformly drawn runs, which the bound counts
  double violation_probability_upper{NAN};
  std::string counterexample_file;  ///< relative to the output folder; empty if none
  std::string replay_command;
  /// Violations of runs whose replay did not reproduce them (numerical
  /// disagreements, both rhos in each); with none that replays the rate is
  /// unresolved: neither violated nor clean.
  std::vector<std::string> disagreements;
  bool unresolved() const { return !falsified && !disagreements.empty(); }
  bool clean() const { return !falsified && disagreements.empty(); }
};

/// The fastest rate of `rates` with a violation that replays (NaN: none).
double FastestViolatedRate(const std::vector<RateEvidence>& rates);
/// The slowest rate at which, and at every faster rate searched, every
/// search was clean: no violation, none unresolved (NaN: not even the
/// fastest).
double SlowestCleanRate(const std::vector<RateEvidence>& rates);

/// A robot's summary for the report.
struct RobotSummary {
  std::string name, file;
  std::string srdf;    ///< "" without one
  /// model::HashFiles of every file the robot was read from (the
  /// description, its SRDF and meshes): the hash replay compares.
  std::string hash;
  double total_mass{0}, moving_mass{0};
  int collision_pairs{0};
  struct Dof {
    std::string name, type;
    double lower{0}, upper{0}, effort{0};
  };
  std::vector<Dof> dofs;
};

struct Evidence {
  std::string command;           ///< "certify" or "check"
  std::string config_file, config_name, config_hash;
  uint64_t seed{0};
  RobotSummary robot;
  Method method{Method::kApPlus};
  SafetyParams params;
  std::vector<ParamWarning> warnings;  ///< the parameters' (kUnsafe: a precondition broken)
  /// The sampled-data precondition (docs/sampled_data.md): the model's
  /// quantities enclosed over the whole joint box at E = V_c_hat (computed
  /// before any simulation), the maxima it gives (verified upper bounds, and
  /// the enclosure's largest samples beside them), and the bound at every
  /// control rate a deciding run uses. Each rate must pass; a rate whose
  /// bound could not be computed fails the verdict.
  bounds::ModelEnclosure enclosure;
  SampledDataMaxima sampled_data_maxima;   ///< verified (MaximaFromEnclosure)
  SampledDataMaxima sampled_data_samples;  ///< the enclosure's samples: an estimate
  struct RatePrecondition {
    SampledDataBound bound;
    std::vector<std::string> used_by;  ///< "scenario m545_task_pd", "falsification", ...
    /// [J] the largest sum of the dissipation check's per-period tolerances
    /// over consecutive periods above E_A,max in a deciding run at this rate
    /// (assumption S4): added to the peak.
    double accumulated_tolerance{0};
    double peak{NAN};   ///< bound.peak + accumulated_tolerance [J]
    bool passes{false};
  };
  std::vector<RatePrecondition> sampled_data_rates;  ///< ascending by rate
  InvariantTolerances tolerances;
  EvidenceFloor floor;             ///< the least evidence a PASS needs (the config's)
  int control_points{0};           ///< per dof of the falsification's schedules
  std::vector<RunEvidence> runs;
  std::vector<FalsificationEvidence> falsification;
  std::vector<RateEvidence> rate_sweep;
  /// [Hz]: no violation found there nor at any faster rate searched; NaN if
  /// a violation was found at the fastest.
  double slowest_unfalsified_rate{NAN};
  double fastest_falsified_rate{NAN};  ///< [Hz]: the fastest rate with a violation found
  double required_rate{NAN};           ///< [Hz] from the config, NaN if none
  double configured_rate{NAN};    ///< the falsification scenarios' control rate [Hz]
  /// Figures (PNG) in the output folder: file name and caption.
  std::vector<std::pair<std::string, std::string>> figures;
  std::string experiments_table;  ///< Markdown of the comparison, if run
  bool pass{false};
  std::vector<std::string> reasons;  ///< why not, one line each
  /// What the evidence does not show, one line each: invariants no run
  /// deciding the verdict gave a tick to judge ("dissipation: ..."), an
  /// evidence floor the config lowered. Not reasons to fail, but never to be
  /// read as a pass.
  std::vector<std::string> not_shown;
  /// Stages the command did not run (check: the experiments and the
  /// control-rate search), one line each naming what only certify does.
  std::vector<std::string> skipped;
  double wall_time_s{0};
};

/// The precondition's entry for `rate` [Hz] (> 0), computed from the maxima
/// if not there yet; `user` is added to its users.
Evidence::RatePrecondition& PreconditionAt(Evidence* e, double rate, const std::string& user);

/// Decides e->pass and e->reasons from the runs, the falsification, the
/// warnings and the sampled-data precondition at every deciding run's rate.
void DecideVerdict(Evidence* e);

}  // namespace apverify::analysis
