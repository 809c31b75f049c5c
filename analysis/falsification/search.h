#pragma once
/// @file
/// The falsifier: it searches nominal torque schedules (the input f_o of the
/// safety module), or the closed-loop controller's reference and the start
/// state, for a run with robustness rho <= 0, with NLopt's optimizers or
/// uniform random search.

#include <cstdint>
#include <vector>

#include "analysis/falsification/options.h"
#include "analysis/falsification/robustness.h"
#include "analysis/simulation/scenario.h"

namespace apverify::analysis {

/// What a falsification run found.
struct FalsifierResult {
  bool falsified{false};
  long simulations{0};
  Evaluation best;               ///< the smallest rho seen (the violation if falsified)
  long best_index{-1};           ///< its simulation index (0-based)
  /// Simulations up to and including the first violation (-1 if none): the
  /// benchmark's "simulations to falsify", also with keep_going.
  long first_violation_simulations{-1};
  long violations{0};            ///< runs with rho <= 0
  Violation classification{Violation::kNone};
  long numerical_failures{0};    ///< runs that did not complete
  long invalid_runs{0};          ///< runs that left a joint range (no evidence)
  /// Runs in which the module asked for more than the actuators deliver: the
  /// guarantee's assumption was not met there, violation or not.
  long saturated_runs{0};
  /// Decision vectors whose start lay outside the safe start set: not
  /// simulated, not counted in `simulations` (search_start only).
  long rejected_starts{0};
  long uniform_samples{0};       ///< uniformly sampled runs (for the bound)
  long uniform_violations{0};
  /// Uniform samples that did not complete (integrator failure, wall-clock
  /// limit) or left a joint range without a violation before: nothing is
  /// known of them, so the bound counts them as violations (conservative).
  long uniform_incomplete{0};
  /// Clopper-Pearson 95% upper bound on the violation probability of a
  /// uniform input, from the uniform samples (NaN if there were none, or if
  /// the search stopped at a violation, which biases the count).
  double violation_probability_upper{NAN};
  std::vector<uint64_t> restart_seeds;  ///< the seed of each optimizer run
};

/// Searches for an input with rho <= 0, stopping at the first one or after
/// the budget, on the scenario as it is (see SearchScenario for the
/// options' overrides). @throws std::invalid_argument for options that
/// break FalsifierOptions::Validate or a search space the scenario cannot
/// have (the message names the option and its value).
FalsifierResult Falsify(const Scenario& scenario, const FalsifierOptions& options);

}  // namespace apverify::analysis
