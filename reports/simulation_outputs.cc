#include "reports/simulation_outputs.h"

#include "reports/printf.h"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>

#include "model/number_format.h"
#include "reports/json_report.h"

namespace apverify::reports {
namespace {

using nlohmann::json;

}  // namespace

json SimulationSummaryJson(const analysis::Scenario& s, const analysis::SimulationResult& r,
                           const Provenance& provenance) {
  json j;
  j["scenario"] = s.name;
  j["scenario_file"] = s.source;
  j["robot"] = s.robot().name;
  j["method"] = analysis::ToString(s.method);
  j["parameters"] = ParamsToJson(s.method, s.params);
  j["parameters_source"] = s.params_source;
  j["control_rate_hz"] = s.control_rate;
  j["integrator"] = {{"type", analysis::ToString(s.integrator.type)},
                     {"accuracy", s.integrator.accuracy},
                     {"max_step", s.integrator.max_step}};
  j["duration"] = s.duration;
  j["completed"] = r.completed;
  j["failure"] = r.failure;
  j["min_distance"] = Number(r.min_distance);
  j["time_of_min_distance"] = r.time_of_min_distance;
  j["max_energy"] = Number(r.max_energy);
  j["energy_bound"] = Number(r.energy_bound);
  j["energy_bound_exceeded"] = r.energy_bound_exceeded;
  j["collided"] = r.collided;
  j["saturated"] = r.saturated;
  j["assumption"] = r.saturated ? "not met: actuator limits saturated" : "met";
  j["saturated_ticks"] = r.saturated_ticks;
  j["saturation_beyond_tolerance"] = analysis::SaturationBeyondTolerance(r);
  j["end_stops"] = {{"ticks", r.stop_ticks},
                    {"first_time", Number(r.first_stop_time)},
                    {"max_range_excursion", r.max_range_excursion},
                    {"dof", r.range_excursion_dof >= 0
                                ? json(s.model->dofs()[r.range_excursion_dof].name)
                                : json(nullptr)},
                    {"time_of_max_range_excursion", Number(r.time_of_max_range_excursion)},
                    {"left_joint_range", r.left_joint_range}};
  j["max_saturation_ratio"] = r.max_saturation_ratio;
  j["max_tracking_error"] = Number(r.max_tracking_error);
  j["final_tracking_error"] = Number(r.final_tracking_error);
  j["sim_time_s"] = r.sim_time_s;
  j["wall_time_s"] = r.wall_time_s;
  j["real_time_factor"] = r.wall_time_s > 0 ? r.sim_time_s / r.wall_time_s : 0.0;
  j["ticks"] = r.ticks;
  j["warnings"] = analysis::WarningTexts(s.warnings);
  j["provenance"] = ProvenanceToJson(provenance);
  return j;
}

std::string SimulationSummaryText(const analysis::Scenario& scenario,
                                  const analysis::SimulationResult& r, const std::string& out) {
  std::string t = Printf("%s with %s: %s after %.2f s simulated in %.2f s wall (%.0fx real time)\n",
                         scenario.name.c_str(), analysis::ToString(scenario.method),
                         r.completed ? "completed" : "FAILED", r.sim_time_s, r.wall_time_s,
                         r.wall_time_s > 0 ? r.sim_time_s / r.wall_time_s : 0.0);
  if (!r.failure.empty()) t += "  failure: " + r.failure + "\n";
  t += "  parameters: " + scenario.params_source + "\n";
  t += Printf("  min d* = %.4f m at t = %.3f s%s\n", r.min_distance, r.time_of_min_distance,
              r.collided ? "  COLLISION" : "");
  t += Printf("  max E_A = %.1f J, bound V_c_hat = %.1f J%s\n", r.max_energy, r.energy_bound,
              r.energy_bound_exceeded ? "  EXCEEDED" : "");
  t += Printf("  actuators: %s (max |f|/effort = %.2f)\n",
              r.saturated ? "saturated: the guarantee's assumption is not met" : "within limits",
              r.max_saturation_ratio);
  if (r.stop_ticks > 0)
    t += Printf("  end stops: engaged on %ld ticks from t = %.3f s, largest overshoot %s at %s "
                "(t = %.3f s)%s\n",
                r.stop_ticks, r.first_stop_time,
                model::FormatSignificant(r.max_range_excursion, 3).c_str(),
                scenario.model->dofs()[std::max(0, r.range_excursion_dof)].name.c_str(),
                r.time_of_max_range_excursion,
                r.left_joint_range ? "  LEFT THE JOINT RANGE: the run is invalid" : "");
  if (!std::isnan(r.final_tracking_error))
    t += Printf("  tracking error: final %.4f m, max %.4f m\n", r.final_tracking_error,
                r.max_tracking_error);
  t += "  wrote " + out + "/trace.csv and " + out + "/summary.json\n";
  return t;
}

}  // namespace apverify::reports
