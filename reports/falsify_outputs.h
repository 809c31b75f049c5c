#pragma once
/// @file
/// What `apverify falsify` and `apverify replay` write and print: a search's
/// result.json, a replay's JSON and their one-screen summaries.

#include <string>

#include <nlohmann/json.hpp>

#include "analysis/falsification/counterexample.h"
#include "analysis/falsification/replay.h"
#include "analysis/falsification/search.h"
#include "reports/provenance.h"

namespace apverify::reports {

/// result.json of a search of `scenario_file` (its counterexample file, or
/// empty if none).
nlohmann::json FalsifyResultJson(const std::string& scenario_file,
                                 const analysis::Scenario& scenario,
                                 const analysis::FalsifierOptions& options,
                                 const analysis::FalsifierResult& result,
                                 const std::string& counterexample_file, double wall_time_s,
                                 const Provenance& provenance);
/// The console summary of a search.
std::string FalsifySummaryText(const analysis::Scenario& scenario,
                               const analysis::FalsifierOptions& options,
                               const analysis::FalsifierResult& result, double wall_time_s,
                               const std::string& out, const std::string& counterexample_file);

/// A replay's JSON (keys reproduced, robustness, exact_min_distance,
/// classification, ...).
nlohmann::json ReplayJson(const std::string& file, const analysis::Counterexample& c,
                          const analysis::ReplayResult& r);
/// The console summary of a replay.
std::string ReplaySummaryText(const std::string& file, const analysis::Counterexample& c,
                              const analysis::ReplayResult& r);

}  // namespace apverify::reports
