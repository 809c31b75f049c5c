#pragma once
/// @file
/// The certification's checkpoint: OUT/certify_journal.jsonl, a header line
/// (the config's file and hash, the robot's hash, the seed, the stages run,
/// the tool's version), then one line per finished unit (a suite scenario,
/// the experiments, a falsification run, a control rate), appended, flushed
/// and fsynced as each finishes. `certify --resume OUT` takes the units the
/// journal holds and computes the rest; the evidence is the same as an
/// uninterrupted run's. A unit's part is also what a rank of an MPI job
/// sends rank 0.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "analysis/certification/certify_config.h"
#include "analysis/certification/engine.h"

namespace apverify::reports {

/// The journal's file name in the output folder.
inline constexpr const char* kCertifyJournalFile = "certify_journal.jsonl";
/// The note an unfinished certification leaves in its folder (removed when
/// evidence.json is written).
inline constexpr const char* kIncompleteFile = "INCOMPLETE.txt";

/// A unit's part as JSON: every field of its runs, falsification runs and
/// rates, numbers exact. Its counterexamples are not in it (they are files).
nlohmann::json EvidencePartToJson(const analysis::EvidencePart& part);
/// The part back. @throws model::InputError "WHERE: key K = V; RULE".
analysis::EvidencePart EvidencePartFromJson(const nlohmann::json& j, const std::string& where);

/// What the evidence of `config` depends on, besides the config's content:
/// the stages the command runs and whether it draws figures.
struct CertifyRunIdentity {
  std::string command;  ///< "certify" or "check"
  bool experiments{true}, rate_sweep{true}, plots{true};
};

nlohmann::json CertifyJournalHeader(const analysis::CertifyConfig& config,
                                    const CertifyRunIdentity& identity);

/// What differs between a journal's header and this run's, one line each
/// naming the key (the config's hash, the robot's, an option's flag, the
/// version); empty: the journal belongs to this certification.
std::vector<std::string> CertifyJournalMismatches(const nlohmann::json& recorded,
                                                  const nlohmann::json& now);

}  // namespace apverify::reports
