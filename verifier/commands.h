#pragma once
// The tool's commands as plain functions of option structs, so that main.cc
// is the only file that sees the command-line parser. Each returns the exit
// code: 0 success, 1 a check failed or a violation was found, 2 bad input.
#include <cstdint>
#include <string>
#include <vector>

#include "verifier/tune_command.h"  // TuneOptions, RunTune

namespace apverify::verifier {

enum ExitCode { kOk = 0, kFailed = 1, kBadInput = 2 };

struct ModelShowOptions {
  std::string robot;  ///< description file; empty = the built-in M545
  bool json{false};
};
int RunModelShow(const ModelShowOptions& o);

struct ModelCheckOptions {
  std::string file;
};
int RunModelCheck(const ModelCheckOptions& o);

struct ModelPairsOptions {
  std::string robot;
  int sample{0};          ///< random configurations to sample (0 = only list)
  uint64_t seed{1};
  double d0{0.8};         ///< range of the potential [m] for "never within d0"
  bool json{false};
};
int RunModelPairs(const ModelPairsOptions& o);

struct DistanceOptions {
  std::string robot;
  std::vector<double> q;
  std::string backend{"fast"};  ///< fast | exact
  double d0{0.8};
  bool json{false};
};
int RunDistance(const DistanceOptions& o);

struct SimulateOptions {
  std::string scenario;         ///< scenario file (YAML)
  std::string method;           ///< overrides the scenario's method if not empty
  std::string out{"out/simulate"};  ///< folder of trace.csv and summary.json
  bool json{false};             ///< print the summary as JSON
};
int RunSimulate(const SimulateOptions& o);

struct ExperimentCommandOptions {
  std::string which;                    ///< "1", "2", "3" or "all"
  std::string out{"out/experiments"};   ///< folder of every output
  std::string scenarios;                ///< folder of exp*_*.yaml; empty = the shipped one
  double duration{0};                   ///< [s] > 0 overrides the scenarios' durations
  double max_wall_s{0};                 ///< [s] wall-clock limit per run; 0 = none
  bool plots{true};                     ///< render the figures with gnuplot
  bool json{false};                     ///< print summary.json
};
int RunExperimentCommand(const ExperimentCommandOptions& o);

/// The search options falsify and campaign share (see analysis::FalsifierOptions).
struct SearchCliOptions {
  std::string optimizer{"random"};    ///< see analysis::FalsifierOptimizers()
  long budget{100};                   ///< simulations
  uint64_t seed{1};                   ///< master seed
  int threads{1};                     ///< for random search
  int control_points{4};              ///< K per dof
  std::string interpolation{"linear"};  ///< constant | linear | pchip
  double effort_fraction{0.5};        ///< of the actuator limits, (0, 1]
  double duration{0};                 ///< [s] > 0 overrides the scenarios'
  double max_wall_s{60};              ///< [s] per simulation
  bool keep_going{false};             ///< spend the budget searching for the worst violation
  long init_samples{0};               ///< uniform samples before an NLopt optimizer starts
  long restart_after{0};              ///< simulations per NLopt run before a restart; 0 = none
  double initial_step{0};             ///< NLopt local initial step in [0,1] units; 0 = NLopt's
  double box_margin{0};               ///< NLopt searches [-m, 1+m], clamped into the box
  long coarse_restarts{0};            ///< first NLopt runs on constant inputs only
  double saturation_weight{0};        ///< NLopt minimizes rho - w max(0, saturation - 1)
  bool search_start{false};           ///< also search the initial state (the safe start set)
  double start_speed{1};              ///< of the start set's kinetic-energy room, (0, 1]
  bool search_reference{false};       ///< search the closed-loop controller's reference
  double reference_radius{0.5};       ///< [m] widening of the task waypoints' box
  /// "scenario": each scenario's own plant; "fast": every scenario on the
  /// fast plant (eigen-rk-merson at the scenario's accuracy and max step).
  std::string plant{"scenario"};
};

struct FalsifyOptions {
  std::string scenario;               ///< scenario file (YAML)
  SearchCliOptions search;
  std::string out{"out/falsify"};     ///< folder of result.json and counterexample.json
  bool json{false};
};
/// Exit 0: nothing found; 1: a violation found.
int RunFalsify(const FalsifyOptions& o);

struct ReplayOptions {
  std::string file;          ///< counterexample.json
  double tolerance{0.01};    ///< on rho
  double max_wall_s{120};    ///< [s]
  bool json{false};
};
/// Exit 0: reproduced; 1: not reproduced.
int RunReplay(const ReplayOptions& o);

struct CampaignOptions {
  std::string suite;                  ///< a folder of scenario files, or a file listing them
  int runs{10};                       ///< falsification runs per scenario (ARCH-COMP: 10)
  /// Run r of every scenario uses the master seed DeriveSeed(search.seed, r);
  /// the budget defaults to ARCH-COMP's 300.
  SearchCliOptions search{[] {
    SearchCliOptions s;
    s.budget = 300;
    return s;
  }()};
  std::string out{"out/campaign"};
};
/// Exit 0 always when the campaign ran (its findings are in the summary).
int RunCampaign(const CampaignOptions& o);

struct CertifyOptions {
  std::string config;               ///< certification config (YAML); empty = DefaultCertifyConfig()
  std::string out{"out/certify"};   ///< folder of report.html, evidence.json, junit.xml
  bool plots{true};                 ///< figures (gnuplot) in the report
  bool json{false};                 ///< print evidence.json
};
/// The shipped config: the built-in M545 with AP+ (Table 1).
std::string DefaultCertifyConfig();
/// Exit 0: verdict pass; 1: fail (a violation, a broken precondition).
int RunCertify(const CertifyOptions& o);

struct CheckOptions {
  std::string config;               ///< as for certify
  std::string out{"out/check"};     ///< folder of evidence.json and counterexamples
  std::string junit;                ///< JUnit file; empty = OUT/junit.xml
};
/// The CI gate. Exit 0: the invariants hold; 1: violated; 2: bad input.
int RunCheck(const CheckOptions& o);

}  // namespace apverify::verifier
