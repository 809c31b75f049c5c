#pragma once
/// @file
/// What `apverify experiment` (and the experiments of `apverify certify`)
/// write of the paper's experiments: each run's trace and summary, and the
/// experiments' summary.json.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "analysis/simulation/experiments.h"
#include "reports/provenance.h"

namespace apverify::reports {

/// One run's metrics, its parameters and how it ended.
nlohmann::json ExperimentRunJson(const analysis::ExperimentRun& run, bool passage);
/// DIR/expN/{ap,ap+}/trace.csv and summary.json of one experiment.
void WriteExperimentRuns(const analysis::ExperimentResult& e, const std::string& dir,
                         const Provenance& provenance);
/// The experiments' summary.json: definitions, parameters, per experiment
/// the controller and both runs.
nlohmann::json ExperimentsSummaryJson(const std::vector<analysis::ExperimentResult>& results,
                                      const std::string& scenario_dir,
                                      const Provenance& provenance);

}  // namespace apverify::reports
