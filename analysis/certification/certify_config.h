#pragma once
/// @file
/// A certification config: the robot, the safety method and its parameters,
/// the scenario suite, the falsification campaign (budget, seed), the sweep
/// of control rates and the invariants' tolerances. Read by
/// `apverify certify` and `apverify check`.

#include <cstdint>
#include <string>
#include <vector>

#include "analysis/bounds/enclosures.h"
#include "analysis/certification/invariants.h"
#include "analysis/falsification/options.h"
#include "analysis/safety/safety_params.h"
#include "analysis/simulation/scenario.h"

namespace apverify::analysis {

/// The budgeted falsification of a certification: every scenario searched
/// `runs` times by every optimizer with the same search options (their
/// `optimizer` and `seed` are set per run).
struct FalsificationPlan {
  std::vector<Scenario> scenarios;        ///< start states and horizons searched
  std::vector<Optimizer> optimizers{Optimizer::kCrs2, Optimizer::kRandom};
  int runs{1};                             ///< runs per scenario and optimizer
  /// The search: budget 60 simulations, K = 4 control points per dof, half
  /// the actuator limits, 60 s per simulation unless the config says else.
  FalsifierOptions search{[] {
    FalsifierOptions o;
    o.budget = 60;
    return o;
  }()};
};

/// The control-rate search, on the first falsification scenario
/// (analysis/certification/rate_search.h): at each rate several independent
/// runs of the falsification benchmark's search, even runs the benchmark
/// preset from the scenario's start, odd runs the falsification plan's own
/// search (its space, the start searched where it searches it) with the
/// preset's Nelder-Mead settings, each run stopping at its first violation
/// and the rate at the first run whose violation replays. The sweep's rates
/// get `runs`, the bisection probes between the fastest violated and the
/// slowest clean rate `probe_runs`, the self-check of the slowest clean rate
/// twice `probe_runs` with fresh seeds.
struct RateSweepPlan {
  std::vector<double> rates;    ///< [Hz] > 0, ascending; empty: no sweep
  /// The runs' optimizers, run r the (r mod size)-th; empty: Nelder-Mead.
  std::vector<Optimizer> optimizers;
  /// Simulations per run; 0: the benchmark's 300, or the falsification
  /// plan's budget if larger.
  long budget{0};
  int runs{4};                  ///< per rate of the sweep
  int probe_runs{8};            ///< per bisection probe; the self-check twice this
  double resolution{0.1};       ///< stop when slow / fast rate <= 1 + resolution
  int max_probes{4};            ///< bisection probes at most
  /// [Hz] the rate the real controller runs at: a violation found there or at
  /// any faster rate fails the verdict. NaN: none required.
  double required_rate{NAN};
};

struct CertifyConfig {
  std::string source;           ///< the config file
  std::string name;
  uint64_t seed{1};             ///< master seed of every random choice
  std::string robot_path;       ///< every scenario must use this robot (robot_source.path)
  model::RobotSource robot_source;  ///< the config's robot: key
  model::RobotDescription robot;
  Method method{Method::kApPlus};
  SafetyParams params;          ///< Table 1 unless the config sets them
  std::vector<ParamWarning> warnings;  ///< of the parameters (e.g. E_A,max >= V_c_hat)
  std::string params_source;  ///< where the parameters came from (DescribeParamsSource)
  /// The suite, method and parameters replaced by the config's (and the
  /// duration, if the config's `scenario_duration` is set).
  std::vector<Scenario> scenarios;
  bool experiments{true};       ///< run the three comparison experiments
  double experiment_duration{0};  ///< [s] > 0 shortens them; 0 keeps the shipped durations
  FalsificationPlan falsification;
  RateSweepPlan rate_sweep;
  InvariantTolerances tolerances;
  /// The verified enclosure of the sampled-data precondition (the config's
  /// `precondition:` block: tolerance, max_boxes).
  bounds::EnclosureOptions enclosure;
  EvidenceFloor floor;          ///< the least evidence a PASS needs
  /// Every file the result depends on (the config, its scenarios, the robot),
  /// for the config hash.
  std::vector<std::string> inputs;
};

/// Reads and validates a config; scenario paths are relative to the config's
/// folder. Every problem of the file and of the scenario files it names is
/// reported at once (file:line:col: key = value; rule).
/// @throws model::InputError listing every problem.
CertifyConfig LoadCertifyConfig(const std::string& path);

}  // namespace apverify::analysis
