#pragma once
#include <string>

#include <nlohmann/json.hpp>

#include "analysis/falsification/options.h"
#include "analysis/safety/safety_params.h"
#include "analysis/simulation/scenario.h"
#include "reports/provenance.h"

namespace apverify::reports {

/// The method's parameters as JSON (the fields of ApParams or ApPlusParams).
nlohmann::json ParamsToJson(analysis::Method method, const analysis::SafetyParams& params);
/// The inverse of ParamsToJson: the parameters of `method` read from `j`,
/// starting from Table 1 (a key ParamsToJson writes but `j` lacks keeps its
/// default). @throws std::invalid_argument naming a key of the wrong type.
analysis::SafetyParams ParamsFromJson(analysis::Method method, const nlohmann::json& j);
/// The search options as recorded in the outputs (keys: the field names).
nlohmann::json FalsifierOptionsToJson(const analysis::FalsifierOptions& options);
nlohmann::json ProvenanceToJson(const Provenance& p);
/// A finite number, or null.
nlohmann::json Number(double x);
/// Writes JSON (indented) atomically.
void WriteJson(const std::string& path, const nlohmann::json& j);

}  // namespace apverify::reports
