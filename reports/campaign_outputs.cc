#include "reports/campaign_outputs.h"

#include <cmath>
#include <sstream>

#include "model/number_format.h"
#include "reports/json_report.h"
#include "reports/printf.h"

namespace apverify::reports {

using nlohmann::json;

std::string CampaignCsvHeader() {
  return "scenario,run,seed,falsified,simulations,best_robustness,classification,wall_time_s,"
         "simulations_run,violations,max_saturation_ratio,uniform_samples,"
         "clopper_pearson_upper_95\n";
}

std::string CampaignCsvRow(const analysis::Scenario& sc, const analysis::CampaignRun& run) {
  const analysis::FalsifierResult& res = run.result;
  using model::CsvNumber;  // a non-finite value is an empty field (docs/formats.md)
  std::ostringstream csv;
  csv << sc.name << "," << run.run << "," << run.seed << "," << (res.falsified ? 1 : 0) << ","
      << (res.falsified ? res.first_violation_simulations : res.simulations) << ","
      << CsvNumber{res.best.robustness.rho} << "," << analysis::ToString(res.classification)
      << "," << CsvNumber{run.wall_time_s} << "," << res.simulations << "," << res.violations
      << "," << CsvNumber{res.best.max_saturation_ratio} << "," << res.uniform_samples << ","
      << CsvNumber{res.violation_probability_upper} << "\n";
  return csv.str();
}

std::string CampaignRunLine(const analysis::Scenario& sc, const analysis::CampaignRun& run,
                            int runs, double elapsed_s) {
  const analysis::FalsifierResult& res = run.result;
  return Printf("campaign: %s run %d/%d: %s after %ld simulations, best rho %.4f (%s), %.1f s; "
                "%.0f s so far",
                sc.name.c_str(), run.run + 1, runs, res.falsified ? "falsified" : "not falsified",
                res.falsified ? res.first_violation_simulations : res.simulations,
                res.best.robustness.rho, analysis::ToString(res.classification), run.wall_time_s,
                elapsed_s);
}

std::string CampaignSummaryText(const std::vector<analysis::Scenario>& scenarios,
                                const analysis::CampaignResult& r, int runs) {
  std::string t;
  for (size_t s = 0; s < scenarios.size() && s < r.summaries.size(); ++s) {
    const analysis::CampaignSummary& x = r.summaries[s];
    t += Printf("%-40s falsified %ld/%d  mean %.1f  median %.1f simulations  best rho %.4f  %.1f s\n",
                scenarios[s].name.c_str(), x.falsified_runs, runs, x.mean_simulations,
                x.median_simulations, x.best_rho, x.wall_time_s);
    if (x.saturated_runs > 0)
      t += Printf("%-40s assumption not met: forces saturated in %ld simulation(s)\n", "",
                  x.saturated_runs);
    if (x.invalid_runs > 0 || x.numerical_failures > 0)
      t += Printf("%-40s %ld simulation(s) left a joint range, %ld did not complete\n", "",
                  x.invalid_runs, x.numerical_failures);
    if (!std::isnan(x.clopper_pearson_upper_95))
      t += Printf("%-40s violation probability <= %.3g (Clopper-Pearson 95%%, %ld uniform "
                  "samples)\n", "", x.clopper_pearson_upper_95, x.uniform_samples);
  }
  return t;
}

json CampaignSummaryJson(const std::vector<analysis::Scenario>& scenarios,
                         const analysis::CampaignOptions& o, const analysis::CampaignResult& r,
                         const Provenance& provenance) {
  json summary;
  summary["protocol"] = FalsifierOptionsToJson(o.search);
  summary["protocol"]["runs"] = o.runs;
  summary["provenance"] = ProvenanceToJson(provenance);
  for (size_t s = 0; s < scenarios.size() && s < r.summaries.size(); ++s) {
    const analysis::Scenario& sc = scenarios[s];
    const analysis::CampaignSummary& x = r.summaries[s];
    json classes = json::object();
    for (const auto& [v, n] : x.classifications) classes[analysis::ToString(v)] = n;
    json margins = json::object();
    for (const auto& [m, n] : x.margins) margins[analysis::ToString(m)] = n;
    summary["scenarios"][sc.name] = {
        {"file", sc.source},
        {"method", analysis::ToString(sc.method)},
        {"parameters", ParamsToJson(sc.method, sc.params)},
        // Over the runs done (all of them unless the campaign was interrupted).
        {"falsification_rate", x.runs > 0 ? Number(static_cast<double>(x.falsified_runs) / x.runs)
                                          : Number(NAN)},
        {"falsified_runs", x.falsified_runs},
        {"mean_simulations", Number(x.mean_simulations)},
        {"median_simulations", Number(x.median_simulations)},
        {"best_robustness", Number(x.best_rho)},
        {"classifications", classes},
        {"broken_margins", margins},
        {"actuator_scale", sc.actuator_scale},
        {"control_rate", sc.control_rate},
        {"duration", sc.duration},
        {"uniform_samples", x.uniform_samples},
        {"uniform_violations", x.uniform_violations},
        {"uniform_incomplete", x.uniform_incomplete},
        {"rejected_starts", x.rejected_starts},
        {"saturated_simulations", x.saturated_runs},
        {"assumption", x.saturated_runs > 0 ? "not met: actuator limits saturated" : "met"},
        {"invalid_simulations", x.invalid_runs},
        {"incomplete_simulations", x.numerical_failures},
        {"clopper_pearson_upper_95", Number(x.clopper_pearson_upper_95)},
        {"wall_time_s", x.wall_time_s}};
    if (x.runs != o.runs) summary["scenarios"][sc.name]["runs_done"] = x.runs;
  }
  return summary;
}

}  // namespace apverify::reports
