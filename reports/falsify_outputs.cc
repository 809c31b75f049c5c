#include "reports/falsify_outputs.h"

#include "reports/printf.h"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>

#include "reports/json_report.h"

namespace apverify::reports {

using nlohmann::json;

json FalsifyResultJson(const std::string& scenario_file, const analysis::Scenario& scenario,
                       const analysis::FalsifierOptions& o, const analysis::FalsifierResult& r,
                       const std::string& counterexample_file, double wall,
                       const Provenance& provenance) {
  const analysis::Robustness& b = r.best.robustness;
  json j;
  j["falsified"] = r.falsified;
  j["simulations"] = r.simulations;
  j["best_robustness"] = Number(b.rho);
  j["energy_margin"] = Number(b.energy_margin);
  j["distance_margin"] = Number(b.distance_margin);
  j["min_distance"] = Number(b.min_distance);
  j["max_energy"] = Number(b.max_energy);
  j["energy_bound"] = Number(b.energy_bound);
  j["best_index"] = r.best_index;
  j["first_violation_simulations"] = r.first_violation_simulations;
  j["violations"] = r.violations;
  j["restarts"] = r.restart_seeds.size();
  j["max_saturation_ratio"] = r.best.max_saturation_ratio;
  j["actuator_scale"] = scenario.actuator_scale;
  j["classification"] = analysis::ToString(r.classification);
  j["broken_margin"] = analysis::ToString(r.best.robustness.broken);
  j["violation_time"] = Number(r.best.robustness.violation_time);
  j["counterexample"] = counterexample_file.empty() ? json(nullptr) : json(counterexample_file);
  j["search"] = FalsifierOptionsToJson(o);
  // The protocol's keys at the top level too.
  for (const char* key : {"preset", "seed", "optimizer", "budget", "threads", "control_points",
                          "interpolation", "effort_fraction", "keep_going", "init_samples",
                          "restart_after", "initial_step"})
    j[key] = j["search"][key];
  j["duration"] = scenario.duration;
  j["numerical_failures"] = r.numerical_failures;
  j["invalid_runs"] = r.invalid_runs;
  j["saturated_runs"] = r.saturated_runs;
  j["assumption"] = r.saturated_runs > 0 ? "not met: actuator limits saturated" : "met";
  j["rejected_starts"] = r.rejected_starts;
  j["uniform_samples"] = r.uniform_samples;
  j["uniform_violations"] = r.uniform_violations;
  j["clopper_pearson_upper_95"] = Number(r.violation_probability_upper);
  j["wall_time_s"] = wall;
  j["scenario"] = scenario_file;
  j["method"] = analysis::ToString(scenario.method);
  j["provenance"] = ProvenanceToJson(provenance);
  return j;
}

std::string FalsifySummaryText(const analysis::Scenario& scenario,
                               const analysis::FalsifierOptions& o,
                               const analysis::FalsifierResult& r, double wall,
                               const std::string& out, const std::string& counterexample_file) {
  const analysis::Robustness& b = r.best.robustness;
  const std::string preset = o.preset.empty() ? "" : "preset " + o.preset + ", ";
  std::string t = Printf("%s with %s, %soptimizer %s, seed %llu: %s after %ld simulations (%.1f s)\n",
                         scenario.name.c_str(), analysis::ToString(scenario.method),
                         preset.c_str(), analysis::ToString(o.optimizer),
                         static_cast<unsigned long long>(o.seed),
                         r.falsified ? "FALSIFIED" : "no violation found", r.simulations, wall);
  t += Printf("  best rho = %.4f (energy margin %.4f, distance margin %.4f), %s\n", b.rho,
              b.energy_margin, b.distance_margin, analysis::ToString(r.classification));
  if (r.falsified)
    t += Printf("  first violation at simulation %ld; %ld violating simulation(s)%s\n",
                r.first_violation_simulations, r.violations,
                o.keep_going ? "" : " (stopped at the first)");
  if (r.saturated_runs > 0)
    t += Printf("  assumption not met: the module's forces exceeded the actuator limits in %ld "
                "of %ld simulations (the guarantee assumes feasible forces)\n",
                r.saturated_runs, r.simulations);
  if (r.invalid_runs > 0)
    t += Printf("  %ld simulation(s) left a joint range by more than the tolerance: invalid, "
                "no evidence either way\n",
                r.invalid_runs);
  if (r.numerical_failures > 0)
    t += Printf("  %ld simulation(s) did not complete\n", r.numerical_failures);
  if (o.space.search_start)
    t += Printf("  %ld proposed start(s) outside the safe start set, not simulated\n",
                r.rejected_starts);
  if (!std::isnan(r.violation_probability_upper))
    t += Printf("  violation probability <= %.4g (Clopper-Pearson 95%%, %ld uniform samples)\n",
                r.violation_probability_upper, r.uniform_samples);
  t += "  wrote " + out + "/result.json" +
       (counterexample_file.empty() ? "" : " and " + counterexample_file) + "\n";
  return t;
}

json ReplayJson(const std::string& file, const analysis::Counterexample& c,
                const analysis::ReplayResult& r) {
  const analysis::Robustness& b = r.evaluation.robustness;
  const analysis::Robustness& i = r.independent.robustness;
  json j;
  j["status"] = analysis::ToString(r.status);
  j["reproduced"] = r.reproduced;
  j["stale"] = r.stale;
  j["reasons"] = r.reasons;
  j["robustness"] = Number(b.rho);
  j["expected_robustness"] = Number(c.expected_rho);
  j["tolerance"] = Number(r.rho_tolerance);
  j["time_tolerance"] = Number(r.time_tolerance);
  j["energy_margin"] = Number(b.energy_margin);
  j["distance_margin"] = Number(b.distance_margin);
  j["broken_margin"] = analysis::ToString(b.broken);
  j["expected_broken_margin"] = analysis::ToString(c.broken);
  j["violation_time"] = Number(b.violation_time);
  j["expected_violation_time"] = Number(c.violation_time);
  j["min_distance"] = Number(b.min_distance);
  j["exact_min_distance"] = Number(r.exact_min_distance);
  j["inputs_within_bounds"] = r.inputs_within_bounds;
  j["start_in_safe_set"] = r.start_in_safe_set;
  j["start_matches"] = r.start_matches;
  j["params_match"] = r.params_match;
  j["within_joint_ranges"] = r.within_joint_ranges;
  j["max_range_excursion"] = Number(std::max(r.evaluation.max_range_excursion,
                                             r.independent.max_range_excursion));
  j["completed"] = r.evaluation.completed && r.independent.completed;
  j["classification"] = analysis::ToString(r.evaluation.classification);
  j["expected_classification"] = analysis::ToString(c.classification);
  j["integrator_accuracy"] = r.scenario.integrator.accuracy;
  j["max_step"] = r.scenario.integrator.max_step;
  // The scenario's own plant (the reference), whichever the search ran on.
  j["plant"] = analysis::ToString(r.scenario.integrator.type);
  j["searched_plant"] = c.has_integrator_type ? analysis::ToString(c.integrator_type) : "";
  j["independent"] = {{"plant", r.independent_plant},
                      {"robustness", Number(i.rho)},
                      {"broken_margin", analysis::ToString(i.broken)},
                      {"violation_time", Number(i.violation_time)},
                      {"classification", analysis::ToString(r.independent.classification)},
                      {"rho_difference", Number(std::abs(i.rho - b.rho))},
                      {"time_difference", Number(std::abs(i.violation_time - b.violation_time))}};
  j["counterexample"] = file;
  return j;
}

std::string ReplaySummaryText(const std::string& file, const analysis::Counterexample& c,
                              const analysis::ReplayResult& r) {
  const analysis::Robustness& b = r.evaluation.robustness;
  std::string t = Printf("%s: %s\n", file.c_str(), analysis::ToString(r.status));
  for (const std::string& s : r.stale) t += "  stale: " + s + "\n";
  for (const std::string& s : r.reasons) t += "  not reproduced: " + s + "\n";
  if (r.status == analysis::ReplayStatus::kStale) {
    t += "  the inputs changed since it was found: not re-simulated\n";
    return t;
  }
  t += Printf("  rho %.6g (recorded %.6g, tolerance %.3g), %s margin broke at t = %.4g s "
              "(recorded %s at %.4g s), class %s\n",
              b.rho, c.expected_rho, r.rho_tolerance, analysis::ToString(b.broken),
              b.violation_time, analysis::ToString(c.broken), c.violation_time,
              analysis::ToString(r.evaluation.classification));
  t += Printf("  independent check on %s: rho %.6g, %s at t = %.4g s, class %s\n",
              r.independent_plant.c_str(), r.independent.robustness.rho,
              analysis::ToString(r.independent.robustness.broken),
              r.independent.robustness.violation_time,
              analysis::ToString(r.independent.classification));
  t += Printf("  inputs within bounds: %s; exact d* at the critical sample = %.6f m\n",
              r.inputs_within_bounds ? "yes" : "NO", r.exact_min_distance);
  t += Printf("  joints within their ranges: %s\n", r.within_joint_ranges ? "yes" : "NO");
  t += Printf("  re-simulated on %s at accuracy %.3g, max_step %.3g s (found on %s)\n",
              analysis::ToString(r.scenario.integrator.type), r.scenario.integrator.accuracy,
              r.scenario.integrator.max_step,
              c.has_integrator_type ? analysis::ToString(c.integrator_type)
                                    : "an unrecorded plant");
  return t;
}

}  // namespace apverify::reports
