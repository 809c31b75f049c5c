# A small certification with a unit in every stage, for the resume and MPI
# tests: two suite scenarios, the experiments, falsification runs that find
# counterexamples (the low-rate mutant) and runs that do not, and a
# control-rate search with a bisection.
name: resume_ap_plus
seed: 11
robot: builtin
method: {name: ap+}
scenarios: [../../../analysis/scenarios/m545_torque_schedule.yaml, ../../../analysis/scenarios/m545_joint_pd.yaml]
scenario_duration: 3.0
experiments: {enabled: true, duration: 0.6}
falsification:
  scenarios: [../../../analysis/scenarios/mutants/ap_plus_low_rate.yaml, ../../../analysis/scenarios/mutants/ap_plus_control.yaml]
  optimizers: [random, neldermead]
  runs: 2
  budget: 6
  duration: 1.0
rate_sweep: {rates: [20, 1000], budget: 4, runs: 1, probe_runs: 1, max_probes: 2}
# A smoke test, far below the default evidence floor: lowered here, and the
# evidence says so.
evidence_floor: {falsification_simulations: 2, falsification_horizon: 0.5, control_points: 1, suite_time: 0.5}
