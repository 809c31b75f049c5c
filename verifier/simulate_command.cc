// apverify simulate: one closed-loop run of a scenario.
#include <cmath>
#include <cstdio>
#include <iostream>

#include "analysis/simulation/scenario.h"
#include "analysis/simulation/simulator.h"
#include "reports/atomic_file.h"
#include "reports/json_report.h"
#include "verifier/commands.h"
#include "verifier/common.h"

namespace apverify::verifier {

int RunSimulate(const SimulateOptions& o) {
  analysis::Scenario scenario = analysis::LoadScenario(o.scenario);
  if (!o.method.empty()) {
    if (!analysis::ParseMethod(o.method, &scenario.method))
      throw UsageError("--method = " + o.method + "; must be none, ap, ap+ or ap+switch");
    const auto errors = scenario.params.Validate(scenario.method);
    if (!errors.empty()) throw UsageError(errors.front());
    scenario.warnings = scenario.params.Warnings(scenario.method);
  }
  for (const auto& w : scenario.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
  reports::MakeDirectories(o.out);

  analysis::SimulationOptions options;
  const double total = scenario.duration;
  long last_percent = -1;
  options.on_tick = [&](const analysis::TraceRow& row) {
    const long percent = static_cast<long>(100 * row.t / total);
    if (percent != last_percent) {
      last_percent = percent;
      char extra[96];
      std::snprintf(extra, sizeof extra, "%%  t = %.2f s  d* = %.3f m  E_A = %.0f J", row.t,
                    row.diag.d_star, row.diag.E_A);
      ProgressLine("simulating", percent, 100, extra);
    }
  };
  const analysis::SimulationResult r = analysis::Simulate(scenario, options);

  std::vector<std::string> names;
  for (const auto& d : scenario.model->dofs()) names.push_back(d.name);
  reports::WriteFileAtomically(o.out + "/trace.csv", analysis::TraceToCsv(names, r.trace));
  const auto summary =
      reports::SimulationSummaryJson(scenario, r, reports::CurrentProvenance());
  reports::WriteJson(o.out + "/summary.json", summary);

  if (o.json) {
    std::cout << summary.dump(2) << "\n";
  } else {
    std::printf("%s with %s: %s after %.2f s simulated in %.2f s wall (%.0fx real time)\n",
                scenario.name.c_str(), analysis::ToString(scenario.method),
                r.completed ? "completed" : "FAILED", r.sim_time_s, r.wall_time_s,
                r.wall_time_s > 0 ? r.sim_time_s / r.wall_time_s : 0.0);
    if (!r.failure.empty()) std::printf("  failure: %s\n", r.failure.c_str());
    std::printf("  min d* = %.4f m at t = %.3f s%s\n", r.min_distance, r.time_of_min_distance,
                r.collided ? "  COLLISION" : "");
    std::printf("  max E_A = %.1f J, bound V_c_hat = %.1f J%s\n", r.max_energy, r.energy_bound,
                r.energy_bound_exceeded ? "  EXCEEDED" : "");
    std::printf("  actuators: %s (max |f|/effort = %.2f)\n",
                r.saturated ? "saturated: the guarantee's assumption is not met" : "within limits",
                r.max_saturation_ratio);
    if (!std::isnan(r.final_tracking_error))
      std::printf("  tracking error: final %.4f m, max %.4f m\n", r.final_tracking_error,
                  r.max_tracking_error);
    std::printf("  wrote %s/trace.csv and %s/summary.json\n", o.out.c_str(), o.out.c_str());
  }
  return r.completed ? kOk : kFailed;
}

}  // namespace apverify::verifier
