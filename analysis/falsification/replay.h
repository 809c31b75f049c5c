#pragma once
/// @file
/// Replay of a counterexample: the run re-simulated on its scenario's own
/// plant at 10x tighter integrator accuracy, its inputs checked against the
/// search space's bounds, its start against the safe start set, and d* at
/// the critical configuration recomputed with the exact tier.

#include <string>
#include <vector>

#include "analysis/falsification/counterexample.h"
#include "analysis/falsification/robustness.h"
#include "analysis/simulation/scenario.h"

namespace apverify::analysis {

struct ReplayOptions {
  double tolerance{0.01};    ///< on rho
  double max_wall_s{120};    ///< per simulation [s]
};

struct ReplayResult {
  bool reproduced{false};  ///< within bounds and joint ranges, same sign of rho, |drho| <= tolerance
  Scenario scenario;                 ///< as replayed (its own plant, tighter accuracy)
  Evaluation evaluation;             ///< the re-simulation (empty if the start was refused)
  double exact_min_distance{NAN};    ///< exact-tier d* at the critical configuration [m]
  bool inputs_within_bounds{false};  ///< the inputs, the times and the start all check out
  bool start_in_safe_set{false};
  std::string start_problem;         ///< why not (numbers)
  bool start_matches{false};         ///< the recorded start is the one x maps to
  bool params_match{true};           ///< the scenario file's parameters are the recorded ones
  /// The re-simulation kept every joint within its range (to
  /// model::kJointRangeTolerance): a run the machine could make.
  bool within_joint_ranges{false};
};

/// Replays `c`, read from `file` (named in messages). @throws
/// model::InputError naming the file and the key for a counterexample its
/// scenario cannot have (method, duration, search space, decision vector).
ReplayResult Replay(const Counterexample& c, const std::string& file,
                    const ReplayOptions& options = {});

}  // namespace apverify::analysis
