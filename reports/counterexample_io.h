#pragma once
#include <string>

#include <nlohmann/json.hpp>

#include "analysis/falsification/counterexample.h"

namespace apverify::reports {

/// A counterexample as JSON: the scenario (path and key fields), the search
/// space (K, interpolation, effort fraction, bounds), the optimizer, the seed,
/// the decision vector and the torque control points, the expected
/// robustness and its margins, and the tool's version.
nlohmann::json CounterexampleToJson(const analysis::Counterexample& c);

/// Reads a counterexample file written by WriteCounterexample.
/// @throws model::InputError naming the file, the key, the value and the rule.
analysis::Counterexample ReadCounterexample(const std::string& path);

/// Writes the JSON of `c` to `path` atomically.
void WriteCounterexample(const std::string& path, const analysis::Counterexample& c);

}  // namespace apverify::reports
