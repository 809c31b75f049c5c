#pragma once
/// @file
/// A falsification campaign (the ARCH-COMP protocol): every scenario of a
/// suite falsified `runs` times, run r with the master seed
/// DeriveSeed(seed, r), a budget counted in simulations; per scenario the
/// falsification rate, the mean and median simulations to falsify, the
/// classes and the Clopper-Pearson bound of the uniform samples.

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "analysis/falsification/options.h"
#include "analysis/falsification/search.h"
#include "analysis/simulation/scenario.h"

namespace apverify::analysis {

/// The scenario files of a suite: every *.yaml of a folder (sorted), one
/// scenario file (.yaml), or the non-empty, non-comment lines of a list
/// file (relative to it). @throws model::InputError naming the suite (and
/// the line) for a missing file or an empty suite.
std::vector<std::string> SuiteFiles(const std::string& suite);

/// Loads every scenario of `files` as the search runs it (SearchScenario)
/// and checks the search space on each, before any simulation. @throws
/// model::InputError listing every problem of every file.
std::vector<Scenario> LoadSuite(const std::vector<std::string>& files,
                                const FalsifierOptions& search);

struct CampaignOptions {
  int runs{10};               ///< falsification runs per scenario (ARCH-COMP: 10)
  /// The search of every run; its seed is the campaign's master seed.
  FalsifierOptions search{[] {
    FalsifierOptions o;
    o.budget = 300;            // ARCH-COMP's budget
    return o;
  }()};
};

/// One falsification run of the campaign.
struct CampaignRun {
  int scenario{0};             ///< index into the suite
  int run{0};
  uint64_t seed{0};            ///< DeriveSeed(master, run)
  FalsifierOptions options;    ///< as run (the seed set)
  FalsifierResult result;
  double wall_time_s{0};
};

/// One scenario's figures over its runs.
struct CampaignSummary {
  long runs{0};                ///< runs done (CampaignOptions::runs unless interrupted)
  long falsified_runs{0};
  double mean_simulations{NAN}, median_simulations{NAN};  ///< to falsify, of the falsified runs
  double best_rho{INFINITY};
  std::map<Violation, long> classifications;  ///< of the falsified runs
  std::map<Margin, long> margins;             ///< the margin each falsified run broke first
  long uniform_samples{0}, uniform_violations{0}, uniform_incomplete{0};
  long rejected_starts{0};
  long saturated_runs{0};   ///< simulations whose forces saturated (assumption not met)
  long invalid_runs{0};     ///< simulations that left a joint range
  long numerical_failures{0};  ///< simulations that did not complete
  /// Clopper-Pearson 95% over every run's uniform samples (incomplete ones
  /// counted as violations); NaN where runs stopped at a violation among
  /// them, which biases the sample.
  double clopper_pearson_upper_95{NAN};
  double wall_time_s{0};
};

struct CampaignResult {
  std::vector<CampaignRun> runs;            ///< scenario major, run minor
  std::vector<CampaignSummary> summaries;   ///< one per scenario
};

/// What a campaign tells its caller while it runs (each may be empty).
struct CampaignHooks {
  /// After every simulation of a run.
  std::function<void(const Scenario&, int run, long simulations, double best_rho)> on_progress;
  /// After every run, in order (write its counterexample, print a line).
  std::function<void(const Scenario&, const CampaignRun&)> on_run;
};

/// Runs the campaign. @throws std::invalid_argument for runs < 1 or options
/// that break FalsifierOptions::Validate.
CampaignResult RunCampaign(const std::vector<Scenario>& scenarios, const CampaignOptions& options,
                           const CampaignHooks& hooks = {});

/// The campaign's pieces, for a caller that runs the (scenario, run) tasks
/// elsewhere (other processes, a resumed journal): RunCampaign is
/// CheckCampaignOptions, RunCampaignTask over every task in order, then
/// SummarizeCampaign. @throws std::invalid_argument as RunCampaign does.
void CheckCampaignOptions(const CampaignOptions& options);

/// Run `run` of scenario `index` (its seed DeriveSeed(master, run)): a
/// function of the scenario, the options and the run's identity alone.
/// `on_progress` (may be empty) is called after every simulation.
CampaignRun RunCampaignTask(const Scenario& scenario, int index, int run,
                            const CampaignOptions& options,
                            const std::function<void(long, double)>& on_progress = {});

/// The result of the runs done, in any order: sorted scenario major, run
/// minor, and folded into one summary per scenario (of `num_scenarios`).
/// A scenario's summary covers the runs it has (CampaignSummary::runs).
CampaignResult SummarizeCampaign(size_t num_scenarios, const CampaignOptions& options,
                                 std::vector<CampaignRun> runs);

}  // namespace apverify::analysis
