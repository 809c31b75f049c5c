// apverify campaign: the falsification benchmark protocol (ARCH-COMP) over a
// suite of scenarios.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <sstream>

#include <unistd.h>

#include "analysis/falsification/campaign.h"
#include "reports/atomic_file.h"
#include "reports/campaign_outputs.h"
#include "reports/counterexample_io.h"
#include "reports/json_report.h"
#include "verifier/common.h"

namespace apverify::verifier {

int RunCampaign(CampaignOptions o) {
  if (o.campaign.runs < 1)
    throw UsageError("--runs = " + std::to_string(o.campaign.runs) + "; must be >= 1");
  ApplySearchFlags(o.flags, &o.campaign.search);
  const auto scenarios = analysis::LoadSuite(analysis::SuiteFiles(o.suite), o.campaign.search);
  reports::MakeDirectories(o.out);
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
    char line[400];
    std::snprintf(line, sizeof line,
                  "campaign: %s run %d/%d: %s after %ld simulations, best rho %.4f (%s), "
                  "%.1f s; %.0f s so far",
                  sc.name.c_str(), run.run + 1, o.campaign.runs,
                  res.falsified ? "falsified" : "not falsified",
                  res.falsified ? res.first_violation_simulations : res.simulations,
                  res.best.robustness.rho, analysis::ToString(res.classification),
                  run.wall_time_s,
                  std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    Log(line);
  };
  for (const auto& sc : scenarios) reports::MakeDirectories(o.out + "/" + sc.name);
  const analysis::CampaignResult r = analysis::RunCampaign(scenarios, o.campaign, hooks);
  for (size_t s = 0; s < scenarios.size(); ++s) {
    const analysis::CampaignSummary& x = r.summaries[s];
    std::printf("%-40s falsified %ld/%d  mean %.1f  median %.1f simulations  best rho %.4f  %.1f s\n",
                scenarios[s].name.c_str(), x.falsified_runs, o.campaign.runs, x.mean_simulations,
                x.median_simulations, x.best_rho, x.wall_time_s);
    if (!std::isnan(x.clopper_pearson_upper_95))
      std::printf("%-40s violation probability <= %.3g (Clopper-Pearson 95%%, %ld uniform "
                  "samples)\n", "", x.clopper_pearson_upper_95, x.uniform_samples);
  }
  reports::WriteFileAtomically(o.out + "/campaign.csv", csv.str());
  reports::WriteJson(o.out + "/summary.json", reports::CampaignSummaryJson(
                                                   scenarios, o.campaign, r,
                                                   reports::CurrentProvenance()));
  std::printf("wrote %s/campaign.csv and %s/summary.json\n", o.out.c_str(), o.out.c_str());
  return kOk;
}

}  // namespace apverify::verifier
