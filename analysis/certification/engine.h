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
#include "analysis/simulation/experiments.h"

namespace apverify::analysis {

struct CertificationOptions {
  std::string command{"certify"};  ///< recorded in the evidence
  /// The output folder the hooks write to: the replay commands name files
  /// in it.
  std::string out;
  bool experiments{true};          ///< run the comparison experiments (if the config asks)
  bool rate_sweep{true};           ///< run the config's control-rate sweep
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
  /// Stage 5: the falsification scenario at every rate of the sweep.
  void RunRateSweep();
  /// Every optimizer's full search of `base` at `rate` [Hz].
  RateEvidence SearchRate(const Scenario& base, double rate, bool probe);
  /// The evidence with its verdict decided.
  Evidence Finish();
  const Evidence& evidence() const { return e_; }

 private:
  void Stage(const std::string& line) const;
  const CertifyConfig& c_;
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
