// apverify falsify / replay: search for a violation of the AP+ (or AP)
// guarantee, and re-check a counterexample.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "analysis/falsification/counterexample.h"
#include "analysis/falsification/input_mapping.h"
#include "analysis/falsification/replay.h"
#include "analysis/falsification/search.h"
#include "reports/atomic_file.h"
#include "reports/counterexample_io.h"
#include "reports/falsify_outputs.h"
#include "reports/json_report.h"
#include "analysis/falsification/sampled_data_gate.h"
#include "verifier/common.h"

namespace apverify::verifier {

int RunFalsify(FalsifyOptions o) {
  ApplySearchFlags(o.flags, &o.search);
  analysis::Scenario scenario;
  try {
    scenario = analysis::SearchScenario(analysis::LoadScenario(o.scenario), o.search);
    const analysis::InputMapping check(scenario, *scenario.model, o.search.space);
    // Violations at a rate where the sampled-data bound fails are class
    // precondition (the verified enclosure, from the cache after the first).
    analysis::AttachSampledData(&scenario);
  } catch (const std::invalid_argument& e) {
    throw UsageError(o.scenario + ": " + e.what());
  }
  if (scenario.control_rate == 0)
    Log("warning: " + o.scenario + ": control_rate = 0 (continuous control) can crawl; the " +
        "falsifier runs it with max_wall_s = " + std::to_string(o.search.max_wall_s) +
        " s per simulation");
  for (const auto& w : scenario.warnings) Log("warning: " + w.text);
  reports::PrepareOutputFolder(o.out);
  SearchProgress progress("falsifying", o.search.budget);
  o.search.on_progress = [&](long done, double best) { progress.Update(done, best); };
  const auto start = std::chrono::steady_clock::now();
  analysis::FalsifierResult r;
  try {
    r = analysis::Falsify(scenario, o.search);
  } catch (const std::invalid_argument& e) {  // a setting the search rejects at run time
    throw UsageError(o.scenario + ": " + e.what());
  }
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::string cex;
  if (r.falsified) {
    analysis::Counterexample c = analysis::MakeCounterexample(scenario, o.search, r);
    c.version = reports::VersionString();
    c.scenario_path = std::filesystem::absolute(o.scenario).string();
    cex = o.out + "/counterexample.json";
    reports::WriteCounterexample(cex, c);
  }
  const auto j = reports::FalsifyResultJson(o.scenario, scenario, o.search, r, cex, wall,
                                            reports::CurrentProvenance());
  reports::WriteJson(o.out + "/result.json", j);
  if (progress.tty()) std::fprintf(stderr, "\n");
  if (o.json)
    std::cout << j.dump(2) << "\n";
  else
    std::cout << reports::FalsifySummaryText(scenario, o.search, r, wall, o.out, cex);
  if (r.falsified) return kFailed;
  if (r.numerical_failures > 0) {
    Log("inconclusive: " + std::to_string(r.numerical_failures) + " of " +
        std::to_string(r.simulations) + " simulations did not complete (exit 3)");
    return kIncomplete;
  }
  return kOk;
}

int RunReplay(ReplayOptions o) {
  const analysis::Counterexample c = reports::ReadCounterexample(o.file);
  o.replay.current_version = reports::VersionString();
  const analysis::ReplayResult r = analysis::Replay(c, o.file, o.replay);
  if (!r.start_in_safe_set && !r.start_problem.empty())
    Log(o.file + ": the start lies outside the safe start set: " + r.start_problem);
  if (o.json)
    std::cout << reports::ReplayJson(o.file, c, r).dump(2) << "\n";
  else
    std::cout << reports::ReplaySummaryText(o.file, c, r);
  return r.reproduced ? kOk : kFailed;
}

}  // namespace apverify::verifier
