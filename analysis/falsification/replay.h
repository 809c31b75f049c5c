#pragma once
/// @file
/// Replay of a counterexample from the source of truth: the run rebuilt from
/// its scenario file and robot as they are now (only the searched input, x,
/// is taken from the counterexample file, checked against the scenario's
/// bounds), every recorded field compared with them, and the input run twice
/// more as an independent numerical check: on the scenario's own plant at a
/// finer discretisation (accuracy and max_step 10x smaller), and on the other
/// plant (the fast plant for a Simbody scenario and back). Reproduced needs
/// both runs complete, within the joint ranges, agreeing with each other and
/// with the record on the class, the broken margin, rho and the violation
/// time, and, where the distance broke, the exact tier's d*.

#include <string>
#include <vector>

#include "analysis/falsification/counterexample.h"
#include "analysis/falsification/robustness.h"
#include "analysis/simulation/scenario.h"

namespace apverify::analysis {

struct ReplayOptions {
  /// On rho; 0: derived from the integrators' error bounds (RhoTolerance).
  double tolerance{0};
  double max_wall_s{120};       ///< per simulation [s]
  std::string current_version;  ///< the replaying tool's; empty: not compared
};

enum class ReplayStatus {
  kReproduced,     ///< the scenario defines the run and both checks agree with the record
  kStale,          ///< the inputs changed since it was found (ReplayResult::stale says which)
  kNotReproduced,  ///< the inputs are those it was found with, the run is not (reasons)
};
/// "reproduced", "stale", "not_reproduced".
const char* ToString(ReplayStatus s);

struct ReplayResult {
  ReplayStatus status{ReplayStatus::kNotReproduced};
  bool reproduced{false};            ///< status == kReproduced
  std::vector<std::string> stale;    ///< "FIELD: recorded A, now B", one per changed input
  std::vector<std::string> reasons;  ///< why not reproduced, naming the field
  Scenario scenario;                 ///< as replayed (its own plant, finer)
  Evaluation evaluation;             ///< the reference re-simulation (empty if refused)
  Evaluation independent;            ///< the same input on the other plant
  std::string independent_plant;     ///< its integrator
  double exact_min_distance{NAN};    ///< exact-tier d* at the critical configuration [m]
  double rho_tolerance{NAN};         ///< used on rho
  double time_tolerance{NAN};        ///< used on the violation time [s]
  bool inputs_within_bounds{false};  ///< the inputs, the times and the start all check out
  bool start_in_safe_set{false};
  std::string start_problem;         ///< why not (numbers)
  bool start_matches{false};         ///< the recorded start is the one x maps to
  bool params_match{true};           ///< the scenario file's parameters are the recorded ones
  /// Both re-simulations kept every joint within its range (to
  /// model::kJointRangeTolerance): a run the machine could make.
  bool within_joint_ranges{false};
};

/// The tolerance on rho of a run with relative accuracy `accuracy` and at
/// most `steps` integration steps: an error-controlled integrator's global
/// error is at most about steps x accuracy (relative); at least 1e-4, at
/// most 0.01.
double RhoTolerance(double accuracy, double steps);

/// Replays `c`, read from `file` (named in messages). @throws
/// model::InputError naming the file and the key for a counterexample its
/// scenario cannot have (search space, decision vector).
ReplayResult Replay(const Counterexample& c, const std::string& file,
                    const ReplayOptions& options = {});

/// Replay against `as_is`, the scenario the file would define, classified
/// with its sampled-data maxima (Replay attaches them; none: no run is class
/// precondition by the sampled-data bound): what a search checks before it
/// writes a counterexample, so that no file it leaves fails Replay.
ReplayResult ReplayAgainst(const Counterexample& c, const Scenario& as_is,
                           const std::string& file, const ReplayOptions& options = {});

}  // namespace apverify::analysis
