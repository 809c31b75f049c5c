#include "reports/experiment_outputs.h"

#include "analysis/simulation/simulator.h"
#include "reports/atomic_file.h"
#include "reports/json_report.h"
#include "reports/simulation_outputs.h"

namespace apverify::reports {
namespace {

using analysis::ExperimentResult;
using analysis::ExperimentRun;
using nlohmann::json;

const char* const kXsDefinition =
    "x_S: coordinate of the tracked shovel point along the cabin's x axis (horizontal, in the "
    "boom's plane, pointing where the excavator faces) = sqrt(r^2 - b^2), r the point's "
    "horizontal distance from the slewing axis, b the boom plane's offset from it; the "
    "reference's x_S uses the same formula";
const char* const kDeflectionDefinition =
    "peak_deflection: max over the trace of |x_S - x_S,ref| [m]";

}  // namespace

json ExperimentRunJson(const ExperimentRun& run, bool passage) {
  const analysis::ExperimentMetrics& m = run.metrics;
  json j;
  j["method"] = analysis::ToString(run.method);
  j["min_distance"] = Number(m.min_distance);
  j["final_distance"] = Number(m.final_distance);
  j["max_energy"] = Number(m.max_energy);
  j["energy_bound"] = Number(run.result.energy_bound);
  j["collided"] = m.collided;
  j["first_contact_time"] = Number(m.first_contact_time);
  j["max_tracking_error"] = Number(m.max_tracking_error);
  j["final_tracking_error"] = Number(m.final_tracking_error);
  j["peak_deflection"] = Number(m.peak_deflection);
  j["min_x_s"] = Number(m.min_x_s);
  j["final_x_s"] = Number(m.final_x_s);
  j["final_x_s_ref"] = Number(m.final_x_s_ref);
  j["pull_back_time"] = Number(m.pull_back_time);
  j["resumed_tracking"] = m.resumed_tracking;
  if (passage) {
    j["entered_passage"] = m.entered_passage;
    j["final_in_passage"] = m.final_in_passage;
  }
  j["saturated"] = m.saturated;
  j["completed"] = m.completed;
  j["failure"] = run.result.failure;
  j["duration"] = run.scenario.duration;
  j["wall_time_s"] = run.result.wall_time_s;
  j["parameters"] = ParamsToJson(run.method, run.scenario.params);
  return j;
}

void WriteExperimentRuns(const ExperimentResult& e, const std::string& dir,
                         const Provenance& provenance) {
  for (const ExperimentRun* run : {&e.ap, &e.ap_plus}) {
    const std::string d = dir + "/" + e.spec.key + "/" + analysis::ToString(run->method);
    MakeDirectories(d);
    WriteFileAtomically(d + "/trace.csv", analysis::TraceToCsv(e.dof_names, run->result.trace));
    WriteJson(d + "/summary.json", SimulationSummaryJson(run->scenario, run->result, provenance));
  }
}

json ExperimentsSummaryJson(const std::vector<ExperimentResult>& results,
                            const std::string& scenario_dir, const Provenance& prov) {
  json summary;
  summary["provenance"] = ProvenanceToJson(prov);
  summary["scenario_dir"] = scenario_dir;
  summary["definitions"] = {{"x_S", kXsDefinition}, {"peak_deflection", kDeflectionDefinition},
                            {"pull_back_time",
                             "first time the plotted joint's applied force/torque exceeds its "
                             "gravity compensation while the nominal command is below it"}};
  summary["parameters"] = {
      {"ap", ParamsToJson(analysis::Method::kAp, analysis::SafetyParams{})},
      {"ap+", ParamsToJson(analysis::Method::kApPlus, analysis::SafetyParams{})}};
  for (const ExperimentResult& e : results) {
    const analysis::TaskPdParams& c = e.ap_plus.scenario.controller.task_pd;
    json j;
    j["title"] = e.spec.title;
    j["scenario_file"] = e.ap_plus.scenario.source;
    j["controller"] = {{"type", "task_pd"},
                       {"kp", {c.kp[0], c.kp[1], c.kp[2]}},
                       {"kd", {c.kd[0], c.kd[1], c.kd[2]}},
                       {"null_kp", c.null_kp},
                       {"null_kd", c.null_kd},
                       {"dls_damping", c.dls_damping}};
    j["plotted_joint"] = e.spec.plotted_dof;
    if (e.spec.has_passage) j["passage_tolerance"] = e.spec.passage_tolerance;
    j["resume_tolerance"] = e.spec.resume_tolerance;
    j["ap"] = ExperimentRunJson(e.ap, e.spec.has_passage);
    j["ap+"] = ExperimentRunJson(e.ap_plus, e.spec.has_passage);
    summary[e.spec.key] = j;
  }
  return summary;
}

}  // namespace apverify::reports
