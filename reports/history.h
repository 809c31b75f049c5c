#pragma once
/// @file
/// The nights' trend: `campaign --history FILE` appends one JSON line per
/// night (date, commit, seed, options, per scenario the falsification rate,
/// the median simulations to falsify, the best rho, both margins and the
/// classes), and `apverify history FILE` draws best rho and the margins per
/// scenario over the nights, marking the nights a scenario newly falsified
/// (rate > 0 after a night at 0, or its first night) or got fixed (rate 0
/// after a night above 0).

#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "analysis/falsification/campaign.h"
#include "reports/provenance.h"

namespace apverify::reports {

/// The night's line: its provenance, the protocol, the inputs' hashes, the
/// per-scenario figures and (if any) the corpus summary.
nlohmann::json HistoryLine(const std::vector<analysis::Scenario>& scenarios,
                           const analysis::CampaignOptions& options,
                           const analysis::CampaignResult& result, const Provenance& provenance,
                           const nlohmann::json& corpus);

/// Appends `line` to `path` (created if absent) as one line, fsynced; a last
/// line cut short by a kill is dropped first. @throws std::runtime_error
/// naming the file.
void AppendHistoryLine(const std::string& path, const nlohmann::json& line);

struct NightScenario {
  double falsification_rate{NAN}, median_simulations{NAN};
  double best_rho{NAN}, energy_margin{NAN}, distance_margin{NAN};
  bool newly_falsified{false}, fixed{false};  ///< against the previous night it ran
};
struct Night {
  int line{0};
  std::string date, commit;
  std::map<std::string, NightScenario> scenarios;
};

/// Reads a history file, the marks set. A last line cut short (no newline)
/// is dropped; any other bad line is an error. @throws model::InputError
/// naming the file, the line, the key, the value and the rule.
std::vector<Night> ReadHistory(const std::string& path);

/// OUT/history.json (the nights and their marks), OUT/history.png (gnuplot:
/// best rho, energy margin and distance margin per scenario over the
/// nights, marks on the best rho) unless !plots, and OUT/history.html (one
/// self-contained page). Returns the files written.
std::vector<std::string> WriteHistoryReport(const std::vector<Night>& nights,
                                            const std::string& history_file,
                                            const std::string& out, bool plots);

}  // namespace apverify::reports
