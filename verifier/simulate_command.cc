// apverify simulate: one closed-loop run of a scenario.
#include <cstdio>
#include <iostream>

#include "analysis/simulation/scenario.h"
#include "analysis/simulation/simulator.h"
#include "reports/atomic_file.h"
#include "reports/json_report.h"
#include "reports/printf.h"
#include "reports/simulation_outputs.h"
#include "verifier/common.h"

namespace apverify::verifier {

int RunSimulate(const SimulateOptions& o) {
  analysis::Scenario scenario = analysis::LoadScenario(o.scenario);
  if (!o.method.empty() || !o.params.empty()) {
    analysis::SwitchMethod(&scenario, o.method, o.params);
    Log(std::string("method ") + analysis::ToString(scenario.method) + ", parameters: " +
        scenario.params_source);
  }
  for (const auto& w : scenario.warnings) Log("warning: " + w.text);
  reports::PrepareOutputFolder(o.out);
  analysis::SimulationOptions options;
  long last_percent = -1;
  options.on_tick = [&](const analysis::TraceRow& row) {
    const long percent = static_cast<long>(100 * row.t / scenario.duration);
    if (percent == last_percent) return;
    last_percent = percent;
    char extra[96];
    std::snprintf(extra, sizeof extra, "%%  t = %.2f s  d* = %.3f m  E_A = %.0f J", row.t,
                  row.diag.d_star, row.diag.E_A);
    ProgressLine("simulating", percent, 100, extra);
  };
  const analysis::SimulationResult r = analysis::Simulate(scenario, options);
  if (analysis::SaturationBeyondTolerance(r))
    Log(reports::Printf("warning: the module's forces exceeded the actuator limits on %ld of %ld "
                        "ticks (more than %g %%, max |f|/effort %.3g): the guarantee's "
                        "assumption is not met",
                        r.saturated_ticks, r.ticks, 100 * analysis::kSaturationTolerance,
                        r.max_saturation_ratio));
  std::vector<std::string> names;
  for (const auto& d : scenario.model->dofs()) names.push_back(d.name);
  reports::WriteFileAtomically(o.out + "/trace.csv", analysis::TraceToCsv(names, r.trace));
  const auto summary = reports::SimulationSummaryJson(scenario, r, reports::CurrentProvenance());
  reports::WriteJson(o.out + "/summary.json", summary);
  if (o.json)
    std::cout << summary.dump(2) << "\n";
  else
    std::cout << reports::SimulationSummaryText(scenario, r, o.out);
  return r.completed && !r.collided && !r.energy_bound_exceeded ? kOk : kFailed;
}

}  // namespace apverify::verifier
