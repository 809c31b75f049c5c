#include "analysis/falsification/counterexample.h"

#include "analysis/falsification/input_mapping.h"

namespace apverify::analysis {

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
  return c;
}

}  // namespace apverify::analysis
