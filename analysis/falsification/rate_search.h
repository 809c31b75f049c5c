#pragma once
/// @file
/// The search at one control rate, as certify's rate search and tune's
/// trade-off run it: several independent falsification runs, each stopping
/// at its first violation, and every violation replayed (finer, and on the
/// other plant) before it counts. Run r uses seed
/// DeriveSeed(master, Fnv1a64(label) + r): the same inputs at every rate of
/// one search, fresh ones under another label. Even runs are the
/// falsification benchmark's preset from the scenario's start; odd runs the
/// given search (its space, the start searched where it searches it) with the
/// preset's Nelder-Mead settings.
///
/// The runs go to up to `threads` threads in index order; the rate is
/// decided by the first run (by index) whose violation replays, and the
/// runs after it are not counted (nor, where they have not begun, started).
/// Every run before it completes, so the result is the same at any thread
/// count.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "analysis/falsification/counterexample.h"
#include "analysis/falsification/options.h"
#include "analysis/falsification/search.h"
#include "analysis/simulation/scenario.h"

namespace apverify::analysis {

struct RateRun;

/// Simulations per run of the falsification benchmark (ARCH-COMP's budget).
constexpr long kBenchmarkBudget = 300;

struct RateSearchOptions {
  /// The search the odd runs use (the falsification plan's); its budget is
  /// replaced by `budget`, its optimizer by `optimizers`.
  FalsifierOptions search;
  /// The runs' optimizers, run r the (r mod size)-th; empty: Nelder-Mead.
  std::vector<Optimizer> optimizers;
  long budget{kBenchmarkBudget};  ///< simulations per run
  int runs{4};           ///< >= 1
  uint64_t master_seed{1};
  std::string label{"rate_search"};  ///< names the seeds' stream
  int threads{1};        ///< >= 1; the result does not depend on it
  /// The check a violation must pass to count: "" if its replay reproduces
  /// it, else why not. Empty: ReplayDisagreement (a test may put another).
  std::function<std::string(const Counterexample&, const Scenario&)> replay_check;
  /// Progress of run `run` (may be called from several threads at once,
  /// under a lock); may be empty.
  std::function<void(int run, long done, long budget, double best_rho)> on_progress;
  /// Runs the `n` runs elsewhere (the ranks of an MPI job, each computing
  /// `one(i)` or its own process's equal) and returns all of them in order;
  /// only `result`, `reproduced` and `disagreement` need be set. Empty: here,
  /// on `threads` threads.
  std::function<std::vector<RateRun>(int n, const std::function<RateRun(int)>& one)>
      execute;
};

/// Run `run`'s options (seed, optimizer, budget, space) as SearchAtRate
/// uses them.
FalsifierOptions RateRunOptions(const RateSearchOptions& options, int run);

/// One run of the search.
struct RateRun {
  int run{0};
  FalsifierOptions options;   ///< as run (seed, optimizer, space)
  FalsifierResult result;
  /// A violation whose replay agrees (the counterexample below is evidence).
  bool reproduced{false};
  /// A violation the replay did not reproduce: both rhos and why.
  std::string disagreement;
  Counterexample counterexample;  ///< of a violation (reproduced or not)
};

struct RateSearchResult {
  double rate{0};               ///< [Hz]
  /// The runs counted, in order: every run, or those up to and including
  /// the first whose violation replays.
  std::vector<RateRun> runs;
  int deciding_run{-1};         ///< index of that run, -1 if none
  long simulations{0};          ///< over the runs counted
  double best_rho{NAN};         ///< the smallest over the runs counted
  long uniform_samples{0}, uniform_violations{0};
  bool falsified() const { return deciding_run >= 0; }
  /// Violations that did not replay (numerical disagreements), one line each.
  std::vector<std::string> disagreements() const;
  /// "R runs x N simulations".
  std::string Effort() const;
};

/// Run `run` of the search on `at_rate` (the scenario at the rate searched):
/// the falsification, and the replay check of its violation.
RateRun RunRateRun(const Scenario& at_rate, const RateSearchOptions& options, int run);

/// The runs of the search on `scenario` at `rate` [Hz] (> 0; the scenario's
/// sampled-data maxima classify its violations).
RateSearchResult SearchAtRate(const Scenario& scenario, double rate,
                              const RateSearchOptions& options);

/// Replays `counterexample` of `result` against `scenario`, the run's own
/// scenario: "" if reproduced, else a line with the searched rho, the
/// replayed rhos on both plants and the first reasons.
std::string ReplayDisagreement(const Counterexample& counterexample, const Scenario& scenario,
                               double max_wall_s);

}  // namespace apverify::analysis
