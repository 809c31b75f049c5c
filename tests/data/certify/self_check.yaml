# The quick certification with a deliberately weak rate search (1 run of 3
# simulations per rate): the self-check (fresh seeds, twice the probes' runs)
# finds the violations the first search missed, and every counterexample
# it writes replays (tests/verifier/certify_test.cc).
name: self_check_ap_plus
seed: 7
robot: builtin
method: {name: ap+}
scenarios: [../../../analysis/scenarios/m545_torque_schedule.yaml]
scenario_duration: 1.0
experiments: {enabled: false}
falsification:
  scenarios: [../../../analysis/scenarios/mutants/ap_plus_control.yaml]
  optimizers: [random]
  budget: 4
  duration: 0.8
rate_sweep: {rates: [50, 1000], budget: 3, runs: 1, probe_runs: 2}
# A smoke test, far below the default evidence floor: lowered here, and the
# evidence says so ("a PASS is a smoke test, not a certification").
evidence_floor: {falsification_simulations: 2, falsification_horizon: 0.5, control_points: 1, suite_time: 0.5}
