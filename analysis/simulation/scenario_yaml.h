#pragma once
/// @file
/// A scenario as it was run, as a scenario file: the file it was loaded
/// from with the method, its parameters, the duration and the control rate
/// replaced by the run's (a certification or a search may set them over the
/// file's), so that a counterexample names a file that defines its run.

#include <string>

#include "analysis/simulation/scenario.h"

namespace apverify::analysis {

/// The fields of `method`'s parameters are equal in a and b.
bool SameParams(Method method, const SafetyParams& a, const SafetyParams& b);

/// Whether `scenario`'s method, parameters, duration or control rate differ
/// from those of the file it was loaded from (read again). False when the
/// file cannot be read (the replay then reports it).
bool DiffersFromItsFile(const Scenario& scenario);

/// The text of `scenario.source` with `method` (every key of the law's
/// parameters written, numbers exact), `duration` and `control_rate` set to
/// the scenario's, relative robot path made absolute, and `comment` as a
/// header. @throws model::InputError if the file cannot be read.
std::string EffectiveScenarioYaml(const Scenario& scenario, const std::string& comment);

}  // namespace apverify::analysis
