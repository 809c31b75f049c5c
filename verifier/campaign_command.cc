// apverify campaign: the falsification benchmark protocol (ARCH-COMP) over a
// suite of scenarios.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <iostream>
#include <sstream>
#include <vector>

#include <unistd.h>

#include "analysis/falsification/campaign.h"
#include "reports/atomic_file.h"
#include "reports/campaign_outputs.h"
#include "reports/counterexample_io.h"
#include "reports/json_report.h"
#include "verifier/common.h"

namespace apverify::verifier {
namespace {

// Removes what an earlier campaign wrote into OUT (its table, its summary and
// the counterexamples of its runs, OUT/SCENARIO/runN_counterexample.json), so
// that no old run's counterexample survives beside this run's results.
void ClearCampaignOutputs(const std::string& out) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::remove(out + "/campaign.csv", ec);
  fs::remove(out + "/summary.json", ec);
  const std::string suffix = "_counterexample.json";
  std::vector<fs::path> files, dirs;
  for (const fs::directory_entry& dir : fs::directory_iterator(out, ec)) {
    if (!dir.is_directory(ec) || dir.is_symlink(ec)) continue;
    const size_t before = files.size();
    for (const fs::directory_entry& f : fs::directory_iterator(dir.path(), ec)) {
      const std::string name = f.path().filename().string();
      if (name.rfind("run", 0) == 0 && name.size() > suffix.size() &&
          name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0 &&
          f.is_regular_file(ec))
        files.push_back(f.path());
    }
    if (files.size() > before) dirs.push_back(dir.path());  // emptied below: removed then
  }
  for (const fs::path& f : files) fs::remove(f, ec);
  for (const fs::path& d : dirs)
    if (fs::is_empty(d, ec)) fs::remove(d, ec);
}

}  // namespace

int RunCampaign(CampaignOptions o) {
  if (o.campaign.runs < 1)
    throw UsageError("--runs = " + std::to_string(o.campaign.runs) + "; must be >= 1");
  ApplySearchFlags(o.flags, &o.campaign.search);
  const auto scenarios = analysis::LoadSuite(analysis::SuiteFiles(o.suite), o.campaign.search);
  reports::PrepareOutputFolder(o.out);
  ClearCampaignOutputs(o.out);
  const bool tty = ::isatty(STDERR_FILENO) != 0;
  const auto start = std::chrono::steady_clock::now();
  std::ostringstream csv;
  csv << reports::CampaignCsvHeader();
  std::unique_ptr<SearchProgress> progress;
  analysis::CampaignHooks hooks;
  hooks.on_progress = [&](const analysis::Scenario& sc, int run, long done, double best) {
    // Within a run: rewritten in place on a terminal, else a line every 10 s.
    if (done == 1 || !progress)
      progress = std::make_unique<SearchProgress>(
          "campaign", o.campaign.search.budget,
          sc.name + " run " + std::to_string(run + 1) + "/" + std::to_string(o.campaign.runs),
          std::numeric_limits<long>::max(), 10, false);
    progress->Update(done, best);
  };
  hooks.on_run = [&](const analysis::Scenario& sc, const analysis::CampaignRun& run) {
    progress.reset();
    const analysis::FalsifierResult& res = run.result;
    if (res.falsified) {
      analysis::Counterexample c = analysis::MakeCounterexample(sc, run.options, res);
      c.version = reports::VersionString();
      c.scenario_path = std::filesystem::absolute(sc.source).string();
      reports::MakeDirectories(o.out + "/" + sc.name);
      reports::WriteCounterexample(
          o.out + "/" + sc.name + "/run" + std::to_string(run.run) + "_counterexample.json", c);
    }
    csv << reports::CampaignCsvRow(sc, run);
    if (tty) std::fprintf(stderr, "\r\033[K");
    Log(reports::CampaignRunLine(
        sc, run, o.campaign.runs,
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()));
  };
  for (const auto& sc : scenarios) reports::MakeDirectories(o.out + "/" + sc.name);
  const analysis::CampaignResult r = analysis::RunCampaign(scenarios, o.campaign, hooks);
  std::cout << reports::CampaignSummaryText(scenarios, r, o.campaign.runs);
  reports::WriteFileAtomically(o.out + "/campaign.csv", csv.str());
  reports::WriteJson(o.out + "/summary.json", reports::CampaignSummaryJson(
                                                   scenarios, o.campaign, r,
                                                   reports::CurrentProvenance()));
  std::printf("wrote %s/campaign.csv and %s/summary.json\n", o.out.c_str(), o.out.c_str());
  long incomplete = 0;
  for (const analysis::CampaignSummary& sm : r.summaries) incomplete += sm.numerical_failures;
  if (incomplete > 0) {
    Log("inconclusive: " + std::to_string(incomplete) +
        " simulations did not complete (exit 3)");
    return kIncomplete;
  }
  return kOk;
}

}  // namespace apverify::verifier
