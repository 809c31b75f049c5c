#pragma once
#include <string>
#include <utility>
#include <vector>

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

/// Writes the JSON of `c` to `path` atomically (and, for a run its scenario
/// file does not define, that run's scenario beside it: CounterexampleFiles).
void WriteCounterexample(const std::string& path, const analysis::Counterexample& c);

/// The files WriteCounterexample writes for `c` at `path`, as (path, text)
/// pairs in the order written: the run's own scenario file first where it
/// has one (PATH without .json + ".scenario.yaml"), then the JSON. For a
/// process that computes a counterexample and has another write it (the
/// ranks of a distributed campaign). `extra`'s keys (a corpus entry's) join
/// the JSON's top level before its digest.
std::vector<std::pair<std::string, std::string>> CounterexampleFiles(
    const std::string& path, const analysis::Counterexample& c,
    const nlohmann::json& corpus = nullptr);

}  // namespace apverify::reports
