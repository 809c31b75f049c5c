#pragma once
/// @file
/// The tuning's checkpoint: OUT/tune_journal.jsonl, a header line (the
/// config's files' hashes, the robot's, the seed, the options, the tool's
/// version), then one line per finished stage: "main" (the metrics before,
/// the Ceres fit, the metrics after, the sweep and the falsification of the
/// fitted parameters) and "tradeoff/I" per point of the trade-off curve,
/// each appended, flushed and fsynced as it finishes. `tune --resume OUT`
/// takes the stages the journal holds and computes the rest (the
/// reachability samples, which are seeded, are drawn again); the
/// certification of the chosen point resumes from its own journal.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "analysis/tuning/tune_run.h"

namespace apverify::reports {

inline constexpr const char* kTuneJournalFile = "tune_journal.jsonl";

/// A falsifier's result, every field, numbers exact.
nlohmann::json FalsifierResultToJson(const analysis::FalsifierResult& r);
analysis::FalsifierResult FalsifierResultFromJson(const nlohmann::json& j,
                                                  const std::string& where);

/// The main stage's fields of a tuning run (before, fit, after, sweep,
/// falsification and their counts and times).
nlohmann::json TuneMainToJson(const analysis::TuneRunResult& r);
/// Fills those fields of `r`. @throws model::InputError "WHERE: key K = V; RULE".
void TuneMainFromJson(const nlohmann::json& j, const std::string& where,
                      analysis::TuneRunResult* r);

nlohmann::json TradeoffPointToJson(const analysis::TradeoffPoint& p);
analysis::TradeoffPoint TradeoffPointFromJson(const nlohmann::json& j, const std::string& where);

/// What a tuning's results depend on: its config, base scenario, paths and
/// falsification scenario (their files' hashes), the robot, the seed, the
/// outputs asked for (plots, the certification and its template), the
/// tool's version. `threads` is not in it: the results do not depend on it.
nlohmann::json TuneJournalHeader(const analysis::TuneConfig& config, bool plots, bool certify,
                                 const std::string& certify_template);
/// One line per difference, naming the key; empty: the journal is this run's.
std::vector<std::string> TuneJournalMismatches(const nlohmann::json& recorded,
                                               const nlohmann::json& now);

}  // namespace apverify::reports
