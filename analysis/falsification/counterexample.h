#pragma once
/// @file
/// A counterexample: a violation found by a search, with everything needed to
/// replay it (its file format is reports/counterexample_io.h).

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "analysis/falsification/options.h"
#include "analysis/falsification/search.h"
#include "analysis/safety/safety_params.h"
#include "analysis/simulation/scenario.h"

namespace apverify::analysis {

/// A violation, with everything needed to replay it.
struct Counterexample {
  std::string scenario_path;
  std::string scenario_name;
  Method method{Method::kApPlus};
  /// The parameters of the method, as simulated (a certification may set
  /// them over the scenario file's); has_params false for a file that does
  /// not record them (then the scenario's own).
  SafetyParams params;
  bool has_params{false};
  double duration{0};
  double control_rate{0};
  double integrator_accuracy{0};
  IntegratorType integrator_type{IntegratorType::kRkMerson};  ///< the plant it was found on
  bool has_integrator_type{false};  ///< false for a file that does not record it
  Optimizer optimizer{Optimizer::kRandom};
  uint64_t seed{0};
  long budget{0};
  long simulation_index{-1};
  std::string version;
  SearchSpace space;
  Eigen::VectorXd x;
  std::vector<double> times;                ///< control-point times [s]
  /// The input's control points: torques [N m or N], or reference waypoints
  /// ([m] task, [rad or m] joint) with search_space.search_reference.
  std::vector<Eigen::VectorXd> torques;
  Eigen::VectorXd lower, upper;             ///< the bounds of a control point
  Eigen::VectorXd q0, qdot0;                ///< the start state simulated
  double expected_rho{NAN};
  double energy_margin{NAN}, distance_margin{NAN};
  Violation classification{Violation::kNone};
  Margin broken{Margin::kNone};  ///< the margin that broke first
  double violation_time{NAN};    ///< [s] when
  /// The inputs' identities when it was found (InputHashes): replay compares
  /// them with the files as they are. Empty in a file that predates them.
  std::string scenario_hash, robot_hash, params_hash;
  /// Set when the run's method, parameters, duration or rate differ from its
  /// scenario file's: the text of a scenario file that defines the run
  /// (EffectiveScenarioYaml), which the writer saves beside the
  /// counterexample and names as its scenario.
  std::string effective_scenario_yaml;
  /// Read from a file: whether its digest matched its content (false: the
  /// file was edited after it was written, or has no digest).
  bool digest_matches{true};
};

/// The identities of a run's inputs: FNV-1a of the scenario file, of the
/// robot's files (its description, an SRDF, its meshes) and of the method's
/// parameters (every field, exactly).
struct InputHashes {
  std::string scenario, robot, params;
};
InputHashes HashInputs(const Scenario& scenario);
/// The parameters' hash alone (InputHashes::params).
std::string ParamsHash(Method method, const SafetyParams& params);

/// The counterexample of a result's best run (version left empty: the
/// caller's reports::VersionString()).
Counterexample MakeCounterexample(const Scenario& scenario, const FalsifierOptions& options,
                                  const FalsifierResult& result);

}  // namespace apverify::analysis
