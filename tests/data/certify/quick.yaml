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
rate_sweep: {rates: [50, 1000], budget: 2}
