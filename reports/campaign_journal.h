#pragma once
/// @file
/// The campaign's checkpoint: OUT/journal.jsonl, one JSON line per finished
/// run (appended, flushed and fsynced as each run finishes) after a header
/// line holding the campaign's options and its inputs' hashes. `campaign
/// --resume OUT` reads it back, refuses it if the options or the inputs
/// differ, and runs only the runs it lacks. The run record is also the
/// message a rank of a distributed campaign sends rank 0.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "analysis/falsification/campaign.h"

namespace apverify::reports {

/// The journal's file name in the output folder.
inline constexpr const char* kJournalFile = "journal.jsonl";

/// A finished run as one JSON object: every field the campaign's table,
/// summary and history use, numbers exact (shortest round trip; non-finite
/// ones as "inf", "-inf", "nan").
nlohmann::json CampaignRunToJson(const std::string& scenario_name,
                                 const analysis::CampaignRun& run);
/// The run back, its options the campaign's with its seed. @throws
/// model::InputError "WHERE: key K = V; RULE" for a record that is not one.
analysis::CampaignRun CampaignRunFromJson(const nlohmann::json& j, const std::string& where,
                                          const analysis::CampaignOptions& options);

/// The journal's header: the options the results depend on (the search
/// options and runs; threads excepted) and each scenario's name, file and
/// input hashes (scenario file, robot, parameters); the tool's version
/// (not compared: JournalMismatches).
nlohmann::json JournalHeader(const std::vector<analysis::Scenario>& scenarios,
                             const analysis::CampaignOptions& options);

/// What differs between a journal's header and this campaign's, one line
/// each naming the option (its flag) or the scenario and the hash; empty:
/// the journal belongs to this campaign.
std::vector<std::string> JournalMismatches(const nlohmann::json& recorded,
                                           const nlohmann::json& now);

struct Journal {
  nlohmann::json header;
  /// The records in file order (validated: index and run in range, scenario
  /// names matching the header).
  std::vector<nlohmann::json> records;
  std::vector<int> record_lines;  ///< each record's line in the file
  long valid_bytes{0};     ///< the length of the intact prefix (header + records)
  bool torn_tail{false};   ///< a last line cut short (a kill mid-write) was dropped
};

/// Reads any journal of the tool: a header line whose key `journal` is
/// `kind` ("apverify campaign", "apverify certify"), then one JSON object
/// per line. A last line that is incomplete (no newline) or not JSON is
/// dropped (torn_tail); any other bad line is an error. @throws
/// model::InputError naming the file, the line and the rule.
Journal ReadJournalLines(const std::string& path, const std::string& kind);

/// Reads a campaign's journal. A last line that is incomplete (no newline) or not
/// JSON is dropped (torn_tail); any other bad line is an error. @throws
/// model::InputError naming the file, the line, the key and the rule.
Journal ReadJournal(const std::string& path);

/// Appends records to a journal, each line written whole, then fsynced.
class JournalWriter {
 public:
  /// A new journal holding `header` (an old file is replaced), or, with
  /// header null, the existing one cut to `keep_bytes` (dropping a torn
  /// record) and appended to. @throws std::runtime_error naming the file.
  JournalWriter(const std::string& path, const nlohmann::json* header, long keep_bytes = 0);
  ~JournalWriter();
  JournalWriter(const JournalWriter&) = delete;
  JournalWriter& operator=(const JournalWriter&) = delete;
  void Append(const nlohmann::json& record);

 private:
  void WriteLine(const std::string& line);
  std::string path_;
  int fd_{-1};
};

}  // namespace apverify::reports
