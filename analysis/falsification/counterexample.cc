#include "analysis/falsification/counterexample.h"

#include <cstdio>

#include "analysis/falsification/input_mapping.h"
#include "analysis/simulation/scenario_yaml.h"
#include "model/file_hash.h"
#include "model/number_format.h"

namespace apverify::analysis {

std::string ParamsHash(Method method, const SafetyParams& p) {
  std::string text = std::string(ToString(method)) + "\n";
  const auto add = [&text](const auto& fields, const auto& params) {
    for (const auto& f : fields) {
      text += std::string(f.key) + "=";
      if (f.number) text += model::FormatNumber(params.*f.number);
      if (f.flag) text += params.*f.flag ? "true" : "false";
      text += "\n";
    }
  };
  if (method == Method::kAp) add(ApParamFields(), p.ap);
  if (HasEnergyLaw(method))
    add(ApPlusParamFields(), p.ap_plus);
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx",
                static_cast<unsigned long long>(model::Fnv1a64(text)));
  return hex;
}

InputHashes HashInputs(const Scenario& s) {
  InputHashes h;
  h.scenario = model::HashFiles({s.source});
  h.robot = model::HashFiles(s.model->description().input_files);
  h.params = ParamsHash(s.method, s.params);
  return h;
}

Counterexample MakeCounterexample(const Scenario& scenario, const FalsifierOptions& options,
                                  const FalsifierResult& result) {
  const InputMapping mapping(scenario, *scenario.model, options.space);
  Counterexample c;
  c.scenario_path = scenario.source;
  c.scenario_name = scenario.name;
  c.method = scenario.method;
  c.params = scenario.params;
  c.has_params = true;
  c.duration = scenario.duration;
  c.control_rate = scenario.control_rate;
  c.integrator_accuracy = scenario.integrator.accuracy;
  c.integrator_type = scenario.integrator.type;
  c.has_integrator_type = true;
  c.optimizer = options.optimizer;
  c.seed = options.seed;
  c.budget = options.budget;
  c.simulation_index = result.best_index;
  c.space = options.space;
  // What was searched: a reference keeps the scenario's waypoint count and
  // interpolation, whatever the torque settings said.
  c.space.control_points = mapping.control_points();
  c.space.interpolation = mapping.interpolation();
  c.x = result.best.x;
  c.times = mapping.times();
  if (c.x.size() == mapping.dim()) c.torques = mapping.ControlPoints(c.x);
  c.lower = mapping.lower();
  c.upper = mapping.upper();
  c.q0 = result.best.q0;
  c.qdot0 = result.best.qdot0;
  c.expected_rho = result.best.robustness.rho;
  c.energy_margin = result.best.robustness.energy_margin;
  c.distance_margin = result.best.robustness.distance_margin;
  c.classification = result.best.classification;
  c.broken = result.best.robustness.broken;
  c.violation_time = result.best.robustness.violation_time;
  const InputHashes h = HashInputs(scenario);
  c.scenario_hash = h.scenario;
  c.robot_hash = h.robot;
  c.params_hash = h.params;
  if (DiffersFromItsFile(scenario))
    c.effective_scenario_yaml = EffectiveScenarioYaml(
        scenario, "The scenario of counterexample run " + std::to_string(c.simulation_index) +
                      ": " + scenario.source + " with the method, parameters, duration and "
                      "control rate the search ran");
  return c;
}

}  // namespace apverify::analysis
