#pragma once
/// @file
/// A certification config: the robot, the safety method and its parameters,
/// the scenario suite, the falsification campaign (budget, seed), the sweep
/// of control rates and the invariants' tolerances. Read by
/// `apverify certify` and `apverify check`.

#include <cstdint>
#include <string>
#include <vector>

#include "analysis/certification/invariants.h"
#include "analysis/safety/safety_params.h"
#include "analysis/simulation/scenario.h"

namespace apverify::analysis {

/// The budgeted falsification of a certification.
struct FalsificationPlan {
  std::vector<Scenario> scenarios;        ///< start states and horizons searched
  std::vector<std::string> optimizers{"crs2", "random"};  ///< each run on every scenario
  int runs{1};                             ///< runs per scenario and optimizer
  long budget{60};                         ///< simulations per run
  int control_points{4};                   ///< K per dof
  double effort_fraction{0.5};             ///< half-width of the torque box, (0, 1]
  double duration{0};                      ///< [s] > 0 overrides the scenarios'; 0 keeps them
  int threads{1};                          ///< for random search (results do not depend on it)
  double max_wall_s{60};                   ///< per simulation [s]
  // The NLopt settings and the start search (analysis::FalsifierOptions).
  long init_samples{0};
  long restart_after{0};
  double initial_step{0};                  ///< [0, 1]
  double box_margin{0};                    ///< [0, 1]
  long coarse_restarts{0};
  double saturation_weight{0};             ///< >= 0
  bool search_start{false};                ///< also search the start (ap+, ap+switch)
};

/// The sweep of control rates (run on the first falsification scenario).
struct RateSweepPlan {
  std::vector<double> rates;    ///< [Hz] > 0, ascending; empty: no sweep
  std::string optimizer{"random"};
  long budget{16};              ///< simulations per rate
};

struct CertifyConfig {
  std::string source;           ///< the config file
  std::string name;
  uint64_t seed{1};             ///< master seed of every random choice
  std::string robot_path;       ///< every scenario must use this robot
  model::RobotDescription robot;
  Method method{Method::kApPlus};
  SafetyParams params;          ///< Table 1 unless the config sets them
  std::vector<std::string> warnings;  ///< of the parameters (e.g. E_A,max >= V_c_hat)
  /// The suite, method and parameters replaced by the config's (and the
  /// duration, if the config's `scenario_duration` is set).
  std::vector<Scenario> scenarios;
  bool experiments{true};       ///< run the three comparison experiments
  double experiment_duration{0};  ///< [s] > 0 shortens them; 0 keeps the shipped durations
  FalsificationPlan falsification;
  RateSweepPlan rate_sweep;
  InvariantTolerances tolerances;
  /// Every file the result depends on (the config, its scenarios, the robot),
  /// for the config hash.
  std::vector<std::string> inputs;
};

/// Reads and validates a config; scenario paths are relative to the config's
/// folder. Every problem of the file and of the scenario files it names is
/// reported at once (file:line:col: key = value; rule).
/// @throws model::InputError listing every problem.
CertifyConfig LoadCertifyConfig(const std::string& path);

/// FNV-1a (64 bit) of the contents of `files` in order, as 16 hex digits.
std::string HashFiles(const std::vector<std::string>& files);

}  // namespace apverify::analysis
