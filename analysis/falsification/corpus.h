#pragma once
/// @file
/// The counterexample corpus of nightly campaigns: every counterexample
/// found, kept in a folder (one file each, named by its scenario and the
/// hash of its input), replayed by the next campaigns of its scenario before
/// they search. A replay is one simulation of the recorded input x on the
/// scenario as the campaign runs it now:
///  - stale: what gives x its meaning changed (the robot's files, the
///    scenario's setting, i.e. its file without the controller under test,
///    the horizon, the integrator, the search space), each named;
///  - still violating: x still gives rho <= 0 (a valid run);
///  - fixed: it no longer does. The controller under test (the method, its
///    parameters, the control rate) may have changed: that is a fix.
/// The 10x finer, two-plant confirmation of a counterexample stays `apverify
/// replay` (replay.h), whose staleness counts any change of the scenario
/// file, the controller's included.

#include <string>
#include <vector>

#include "analysis/falsification/counterexample.h"
#include "analysis/falsification/options.h"
#include "analysis/simulation/scenario.h"

namespace apverify::analysis {

enum class CorpusStatus { kStillViolating, kFixed, kStale };
/// "still_violating", "fixed", "stale".
const char* ToString(CorpusStatus s);

struct CorpusReplay {
  CorpusStatus status{CorpusStatus::kStale};
  std::vector<std::string> stale;     ///< "FIELD: recorded A, now B"
  std::vector<std::string> changes;   ///< the controller's changes since it was found
  double rho{NAN};                    ///< replayed (NaN if stale)
  Violation classification{Violation::kNone};
  Margin broken{Margin::kNone};
};

/// FNV-1a (16 hex digits) of the scenario file's YAML without its `method`
/// and `control_rate` keys, comments and layout ignored: the scenario's
/// setting, which a fix of the controller leaves alone. "" if unreadable.
std::string SettingHash(const std::string& scenario_file);

/// The identity of a counterexample's input (16 hex digits): scenario name,
/// robot, horizon, search space, x, start. The same input found again (the
/// same seed on another night) has the same key.
std::string CorpusKey(const Counterexample& c);

/// Replays `c` (its scenario's setting hash `recorded_setting` when it was
/// found) on `scenario` as the campaign searches it now (SearchScenario
/// applied), with the campaign's wall-clock limit and refinement.
CorpusReplay ReplayCorpusEntry(const Counterexample& c, const std::string& recorded_setting,
                               const Scenario& scenario, const FalsifierOptions& search);

}  // namespace apverify::analysis
