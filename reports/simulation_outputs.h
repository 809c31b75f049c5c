#pragma once
/// @file
/// What `apverify simulate` writes and prints of one closed-loop run.

#include <string>

#include <nlohmann/json.hpp>

#include "analysis/simulation/scenario.h"
#include "analysis/simulation/simulator.h"
#include "reports/provenance.h"

namespace apverify::reports {

/// A simulation's summary: min_distance, max_energy, energy_bound, collided,
/// saturated, tracking errors, times, with the scenario, parameters and
/// provenance it came from. Non-finite numbers become null.
nlohmann::json SimulationSummaryJson(const analysis::Scenario& scenario,
                                     const analysis::SimulationResult& result,
                                     const Provenance& provenance);
/// The console summary of a run whose outputs went to `out`.
std::string SimulationSummaryText(const analysis::Scenario& scenario,
                                  const analysis::SimulationResult& r, const std::string& out);

}  // namespace apverify::reports
