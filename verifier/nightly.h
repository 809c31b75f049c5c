#pragma once
// The nightly options of campaign: the counterexample corpus (--corpus) and
// the nights' history (--history). Rank 0 only.
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "analysis/falsification/campaign.h"
#include "analysis/falsification/counterexample.h"
#include "verifier/commands.h"

namespace apverify::verifier {

struct NightlyState {
  nlohmann::json corpus_replays = nlohmann::json::array();  ///< one object per entry replayed
  std::map<std::string, std::string> corpus_names;  ///< entries there: file name -> scenario
  long corpus_added{0};
};

/// Checks the corpus folder and the history file before any run. @throws
/// model::InputError naming the option, the path and the reason.
NightlyState PrepareNightly(const CampaignOptions& o,
                            const std::vector<analysis::Scenario>& scenarios);

/// The corpus's entry files (rank 0 lists them, every rank replays some).
std::vector<std::string> CorpusReplayFiles(const std::string& dir);
/// Replays one entry on the suite's scenario of its name (on any rank): its
/// status (still_violating, fixed, stale, unreadable) and the line to print;
/// null for another suite's scenario.
nlohmann::json ReplayCorpusFile(const std::string& file, const CampaignOptions& o,
                                const std::vector<analysis::Scenario>& scenarios);
/// Prints the entry's line and keeps it, in file order (rank 0).
void RecordCorpusReplay(nlohmann::json entry, NightlyState* state);

/// The corpus entry of a counterexample: {"name": file name, "files": [[path,
/// text], ...]}, named SCENARIO-CONTENTHASH.json (on the rank that found it).
nlohmann::json CorpusEntry(const std::string& dir, const analysis::Scenario& scenario,
                           const analysis::Counterexample& c);
/// Writes an entry unless the corpus holds it already (rank 0).
void AddToCorpus(const nlohmann::json& entry, NightlyState* state);

/// The corpus summary into summary.json; the night's line appended to the
/// --history file if the campaign is `complete` (an interrupted one's
/// resume appends it).
void FinishNightly(const CampaignOptions& o, const std::vector<analysis::Scenario>& scenarios,
                   const analysis::CampaignResult& result, bool complete, NightlyState* state,
                   nlohmann::json* summary);

}  // namespace apverify::verifier
