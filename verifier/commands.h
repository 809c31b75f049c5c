#pragma once
// The tool's commands as plain functions of option structs, so that main.cc
// is the only file that sees the command-line parser. Each parses nothing,
// calls the libraries, prints, and returns the exit code: 0 success, 1 a
// check failed or a violation was found, 2 bad input.
#include <cstdint>
#include <string>
#include <vector>

#include "analysis/falsification/campaign.h"
#include "analysis/falsification/options.h"
#include "analysis/falsification/replay.h"

namespace apverify::verifier {

/// 3: no violation found, but some simulations did not complete (falsify,
/// campaign): the search is inconclusive, never a pass.
enum ExitCode { kOk = 0, kFailed = 1, kBadInput = 2, kIncomplete = 3 };

/// A robot named on the command line (model and distance commands); the
/// package folders of --package-path go to model::SetCommandLinePackagePaths.
struct RobotFlags {
  std::string robot;                ///< .yaml/.yml or .urdf; empty = the built-in M545
  std::string srdf;                 ///< optional MoveIt SRDF
  std::vector<std::string> freeze;  ///< JOINT=VALUE: joints held at a value
  std::string group_state;          ///< an SRDF group_state freezing its joints
};

struct ModelShowOptions {
  RobotFlags robot;
  bool json{false};
};
int RunModelShow(const ModelShowOptions& o);

struct ModelCheckOptions {
  RobotFlags robot;  ///< robot.robot is the positional file
};
int RunModelCheck(const ModelCheckOptions& o);

/// model export: the project's YAML description of a robot, or (--urdf) a
/// URDF with its SRDF and meshes.
struct ModelExportOptions {
  RobotFlags robot;
  std::string out;    ///< file to write (.yaml, or .urdf with --urdf)
  bool urdf{false};
};
int RunModelExport(const ModelExportOptions& o);

struct ModelPairsOptions {
  RobotFlags robot;
  int sample{0};          ///< random configurations to sample (0 = only list)
  uint64_t seed{1};
  double d0{0.8};         ///< range of the potential [m] for "never within d0"
  bool json{false};
};
int RunModelPairs(const ModelPairsOptions& o);

struct DistanceOptions {
  RobotFlags robot;
  std::vector<double> q;
  std::string backend{"fast"};  ///< fast | exact
  double d0{0.8};
  bool json{false};
};
int RunDistance(const DistanceOptions& o);

struct SimulateOptions {
  std::string scenario;         ///< scenario file (YAML)
  std::string method;           ///< overrides the scenario's method if not empty
  std::string params;           ///< file whose `method:` block replaces the scenario's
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

/// The names of the search flags' enumerations, parsed into the options by
/// ApplySearchFlags (verifier/common.h).
struct SearchFlags {
  std::string preset{"benchmark"};  ///< analysis::Preset; its values fill unset flags
  std::string optimizer{"neldermead"};
  std::string interpolation{"linear"};
  std::string plant{"scenario"};
};

struct FalsifyOptions {
  std::string scenario;               ///< scenario file (YAML)
  analysis::FalsifierOptions search;
  SearchFlags flags;
  std::string out{"out/falsify"};     ///< folder of result.json and counterexample.json
  bool json{false};
};
/// Exit 0: nothing found; 1: a violation found.
int RunFalsify(FalsifyOptions o);

struct ReplayOptions {
  std::string file;                   ///< counterexample.json
  analysis::ReplayOptions replay;
  bool json{false};
};
/// Exit 0: reproduced; 1: not reproduced.
int RunReplay(ReplayOptions o);

struct CampaignOptions {
  std::string suite;                  ///< a folder of scenario files, or a file listing them
  analysis::CampaignOptions campaign;
  SearchFlags flags;
  std::string out{"out/campaign"};
  bool out_given{false};              ///< --out on the command line
  /// Resume the campaign of this output folder from its journal (the runs it
  /// holds are not run again); empty: a new campaign (the journal restarts).
  std::string resume;
  std::string corpus;                 ///< counterexample corpus folder; empty: none
  std::string history;                ///< JSON-lines file the night's summary is appended to
};
/// Exit 0 when the campaign ran (its findings are in the summary); 3 when
/// simulations did not complete or it was interrupted (SIGINT, SIGTERM).
/// Under mpirun/srun its runs are spread over the ranks, rank 0 writing.
int RunCampaign(CampaignOptions o);

struct HistoryOptions {
  std::string file;                   ///< the --history file of the nights
  std::string out{"out/history"};
  bool plots{true};
};
/// Draws best rho and the margins per scenario over the nights: OUT/history.png,
/// OUT/history.html. Exit 0; 2 for bad input.
int RunHistory(HistoryOptions o);

struct TuneOptions {
  std::string config;            ///< tune config (YAML)
  std::string out{"out/tune"};   ///< folder of every output
  bool plots{true};              ///< render the figures with gnuplot
  bool json{false};              ///< print tune.json
  /// The certification config fitted_certify.yaml derives from (the fitted
  /// parameters replace its method); empty = DefaultCertifyConfig() when
  /// the tuned robot is the built-in M545, none otherwise.
  std::string certify_config;
  bool certify{true};            ///< certify the chosen point into OUT/certify
  bool out_given{false};         ///< --out on the command line
  /// --resume DIR: finish the killed tune of DIR (its journal's stages and
  /// the certification's units are not run again); "" for a new one.
  std::string resume;
};
/// Exit 0: fitted, no violation found with the fitted parameters and, when
/// certified, the certification passed; 1: the falsifier found one, Ceres
/// gave no usable solution or the certification failed; 2: bad input.
int RunTune(const TuneOptions& o);

struct CertifyOptions {
  std::string config;               ///< certification config (YAML); empty = DefaultCertifyConfig()
  std::string out{"out/certify"};   ///< folder of report.html, evidence.json, junit.xml
  bool plots{true};                 ///< figures (gnuplot) in the report
  bool json{false};                 ///< print evidence.json
  /// Print the verdict and what was written on stdout (tune sets false: its
  /// stdout is its own; the log on stderr still has the verdict).
  bool print{true};
  bool out_given{false};            ///< --out on the command line
  /// --resume DIR: finish the killed certify of DIR (its journal's units
  /// are not run again); "" for a new one.
  std::string resume;
  /// Threads over the runs of the control-rate search (0: every core); the
  /// evidence does not depend on it.
  int threads{0};
};
/// The shipped config: the built-in M545 with AP+ (Table 1).
std::string DefaultCertifyConfig();

/// precondition: the sampled-data precondition of a certification config
/// alone (the enclosure, then the bound's terms at each rate).
struct PreconditionOptions {
  std::string config;         ///< certification config; empty = DefaultCertifyConfig()
  std::vector<double> rates;  ///< [Hz]; empty: every rate the config's runs use
  bool json{false};
};
int RunPrecondition(const PreconditionOptions& o);
/// Exit 0: verdict pass; 1: fail (a violation, a broken precondition).
int RunCertify(const CertifyOptions& o);

struct CheckOptions {
  std::string config;               ///< as for certify
  std::string out{"out/check"};     ///< folder of evidence.json and counterexamples
  std::string junit;                ///< JUnit file; empty = OUT/junit.xml
  bool out_given{false};            ///< --out on the command line
  std::string resume;               ///< as for certify
};
/// The CI gate. Exit 0: the invariants hold; 1: violated; 2: bad input.
int RunCheck(const CheckOptions& o);

}  // namespace apverify::verifier
