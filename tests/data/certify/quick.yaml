# A small certification for the tests: the shipped scenarios, shortened.
name: quick_ap_plus
seed: 7
robot: builtin
method: {name: ap+}
scenarios: [../../../analysis/scenarios/m545_torque_schedule.yaml]
scenario_duration: 1.0
experiments: {enabled: true, duration: 1.5}
falsification:
  scenarios: [../../../analysis/scenarios/mutants/ap_plus_control.yaml]
  optimizers: [random]
  budget: 4
  duration: 0.8
rate_sweep: {rates: [50, 1000], budget: 2, runs: 1, probe_runs: 1}
# A smoke test, far below the default evidence floor: lowered here, and the
# evidence says so ("a PASS is a smoke test, not a certification").
evidence_floor: {falsification_simulations: 2, falsification_horizon: 0.5, control_points: 1, suite_time: 0.5}
