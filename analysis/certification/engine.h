#pragma once
/// @file
/// The certification engine behind `apverify certify` and `apverify check`:
/// a config's scenario suite, the comparison experiments, a budgeted
/// falsification (each run's closest approach checked by the exact tier) and
/// a sweep of control rates, every invariant of invariants.h monitored, the
/// evidence gathered and its verdict decided. It writes nothing itself: what
/// must reach a file while it runs (counterexamples as they are found, the
/// experiments' traces and figures) goes to the caller's hooks.

#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "analysis/certification/certify_config.h"
#include "analysis/certification/evidence.h"
#include "analysis/falsification/counterexample.h"
#include "analysis/falsification/rate_search.h"
#include "analysis/simulation/experiments.h"

namespace apverify::analysis {

struct CertificationOptions {
  std::string command{"certify"};  ///< recorded in the evidence
  /// The output folder the hooks write to: the replay commands name files
  /// in it.
  std::string out;
  bool experiments{true};          ///< run the comparison experiments (if the config asks)
  bool rate_sweep{true};           ///< run the config's control-rate sweep
  /// Threads over the runs of the rate search at one rate (0: every core);
  /// the evidence does not depend on it.
  int threads{0};
};

/// What a rate of the control-rate search is (rate_sweep.cc).
enum class RateProbe {
  kSweep,      ///< a rate of the config's sweep
  kBisection,  ///< between the fastest violated and the slowest clean rate
  kSelfCheck,  ///< the slowest clean rate again, fresh seeds, twice the runs
};

/// What one unit of a certification adds to the evidence. The units are
/// each suite scenario, the experiments stage, each falsification run and
/// each control rate searched; a unit's part is what a resumed certification
/// takes from its journal instead of computing the unit again, and what a
/// rank of an MPI job sends rank 0 for a falsification run.
struct EvidencePart {
  std::vector<RunEvidence> runs;
  std::vector<FalsificationEvidence> falsification;
  std::vector<RateEvidence> rates;
  std::vector<std::pair<std::string, std::string>> figures;  ///< (file, caption)
  std::string experiments_table;
  std::vector<std::string> skipped;
  std::vector<std::string> log;  ///< the unit's stage lines, in order
  /// Found by the unit and not yet written (in memory only, never journaled):
  /// the file, relative to the output folder, and the counterexample.
  std::vector<std::pair<std::string, Counterexample>> counterexamples;
};

/// What the engine tells its caller while it runs; every hook may be empty.
struct CertificationHooks {
  /// A line of the log (a stage begins, a run's result).
  std::function<void(const std::string& line)> on_stage;
  /// Progress of a budgeted search.
  std::function<void(const std::string& label, long done, long total, double best_rho)>
      on_search_progress;
  /// Progress within a monitored run, at every tenth of a second simulated.
  std::function<void(const std::string& label, double t, double duration, double d_star,
                     double E_A)>
      on_run_progress;
  /// A counterexample found: the hook writes it under `file`, a name
  /// relative to the output folder, and returns true if it did.
  std::function<bool(const Counterexample& counterexample, const std::string& file)>
      on_counterexample;
  /// An experiment's two runs (the hook writes their traces and figures);
  /// returns the figures to list in the evidence (file, caption).
  std::function<std::vector<std::pair<std::string, std::string>>(const ExperimentResult&)>
      on_experiment;
  /// Resume: the part a journal holds for the unit `key` (false: run it).
  std::function<bool(const std::string& key, EvidencePart* part)> recall;
  /// A unit done and its counterexamples written: the journal's record.
  std::function<void(const std::string& key, const EvidencePart& part)> record;
  /// Runs the falsification runs `units` (ids, in order) wherever the caller
  /// likes (the ranks of an MPI job) and calls `done` on the calling thread
  /// as each finishes, in any order. `run` computes one unit and may run on
  /// another thread; another process computes it with its own
  /// Certification's RunFalsificationUnit. Empty: one after another here.
  std::function<void(const std::vector<int>& units, const std::function<EvidencePart(int)>& run,
                     const std::function<void(int unit, EvidencePart part)>& done)>
      distribute;
  /// The rate search's `n` runs at `rate` (of the search `kind`) wherever the
  /// caller likes (the ranks of an MPI job: another process computes run i
  /// with its own Certification's RunRateSearchRun(rate, kind, i)); returns
  /// every run in order. Empty: here, on CertificationOptions::threads.
  std::function<std::vector<RateRun>(double rate, RateProbe kind, int n,
                                     const std::function<RateRun(int)>& one)>
      distribute_rate_runs;
};

/// One certification, stage by stage (RunCertification runs them all in
/// order; tests run them one at a time).
class Certification {
 public:
  /// Stage 1: the model and the parameters (the robot's summary, the
  /// parameters' warnings).
  Certification(const CertifyConfig& config, CertificationOptions options,
                CertificationHooks hooks);
  ~Certification();
  /// Stage 2: the scenario suite under the invariant monitor.
  void RunSuite();
  /// Stage 3: the three comparison experiments with the config's parameters
  /// (built-in M545 only; their AP runs are a baseline, not evidence).
  void RunExperiments();
  /// Stage 4: every falsification run, its worst input re-simulated under
  /// the monitor and its closest approach checked by the exact tier.
  void RunFalsification();
  /// The falsification stage's runs: (scenario, optimizer, run), scenario major.
  int falsification_units() const;
  /// The journal's key of falsification run `unit`.
  std::string FalsificationKey(int unit) const;
  /// Computes falsification run `unit` and touches nothing else: safe on
  /// another thread, and the same in any process holding the same config.
  /// `live`: its stage lines and search progress go to the hooks as it runs
  /// (else only into the part's log).
  EvidencePart RunFalsificationUnit(int unit, bool live) const;
  /// Stage 5: the falsification scenario at every rate of the sweep.
  void RunRateSweep();
  /// The rate search's runs on `base` at `rate` [Hz] (one unit: its part
  /// holds the rate's evidence and its counterexample, which replays).
  EvidencePart SearchRate(const Scenario& base, double rate, RateProbe kind) const;
  /// Run `run` of the rate search at `rate` of the search `kind`: safe on
  /// another thread, and the same in any process holding the same config.
  RateRun RunRateSearchRun(double rate, RateProbe kind, int run) const;
  /// The evidence with its verdict decided.
  Evidence Finish();
  const Evidence& evidence() const { return e_; }

 private:
  void Stage(const std::string& line) const;
  // The tolerances of a run at `rate` [Hz]: the config's, the verified
  // acceleration bound, and the cap on a period's dissipation tolerance
  // (kMaxPeriodToleranceShare of the energy margin at that rate).
  InvariantTolerances TolerancesAt(double rate) const;
  // The unit's journaled part if resuming, else nullopt-like false.
  bool Recall(const std::string& key, EvidencePart* part) const;
  // A freshly computed unit: its counterexamples written, its record journaled.
  void Commit(const std::string& key, EvidencePart* part) const;
  // The part joins the evidence (`replayed`: from the journal or another
  // rank, its lines are logged now).
  void Add(EvidencePart part, bool log);
  // SearchRate as a unit: recalled, or computed and committed; added.
  void SearchRateUnit(const Scenario& base, double rate, RateProbe kind);
  // The rate search's scenario (the first falsification scenario on the fast
  // plant) and its options for a search of `kind` (progress hooks not set).
  Scenario RateBase() const;
  RateSearchOptions RateOptions(RateProbe kind) const;
  // The bisection between the fastest violated and the slowest clean rate,
  // `*probes` counting the probes spent.
  void Bisect(const Scenario& base, int* probes);
  const CertifyConfig& c_;
  // The config's tolerances, with the verified acceleration bound of the
  // enclosure set for the distance bound.
  InvariantTolerances tol_;
  // The sampled-data maxima, attached to every scenario a search runs (its
  // violations classified against the bound at their rate).
  std::shared_ptr<const SampledDataMaxima> maxima_;
  CertificationOptions o_;
  CertificationHooks hooks_;
  Evidence e_;
  std::shared_ptr<const model::RobotModel> model_;
  double start_{0};
};

/// Runs every stage and returns the evidence with its verdict decided.
Evidence RunCertification(const CertifyConfig& config, const CertificationOptions& options,
                          const CertificationHooks& hooks = {});

/// Quoted for a POSIX shell.
std::string ShellQuote(const std::string& s);

}  // namespace apverify::analysis
