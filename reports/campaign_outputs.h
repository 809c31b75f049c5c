#pragma once
/// @file
/// What a falsification campaign writes: campaign.csv (one row per run) and
/// summary.json (the protocol and, per scenario, the falsification rate, the
/// simulations to falsify, the classes and the Clopper-Pearson bound).

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "analysis/falsification/campaign.h"
#include "reports/provenance.h"

namespace apverify::reports {

/// The header line of campaign.csv.
std::string CampaignCsvHeader();
/// One row of campaign.csv (newline included).
std::string CampaignCsvRow(const analysis::Scenario& scenario, const analysis::CampaignRun& run);
/// The console line of a finished run ("campaign: NAME run 3/10: ...").
std::string CampaignRunLine(const analysis::Scenario& scenario, const analysis::CampaignRun& run,
                            int runs, double elapsed_s);
/// The console summary: a line per scenario (rate, simulations, best rho,
/// the Clopper-Pearson bound).
std::string CampaignSummaryText(const std::vector<analysis::Scenario>& scenarios,
                                const analysis::CampaignResult& result, int runs);
/// summary.json of a campaign.
nlohmann::json CampaignSummaryJson(const std::vector<analysis::Scenario>& scenarios,
                                   const analysis::CampaignOptions& options,
                                   const analysis::CampaignResult& result,
                                   const Provenance& provenance);

}  // namespace apverify::reports
