# A small certification of AP+ on the UR5 for the tests (the shipped
# analysis/scenarios/certify/ur5_ap_plus.yaml, shortened). The UR5 is found
# through package:// (the test gives --package-path).
name: ur5_quick
seed: 3
robot:
  urdf: package://example-robot-data/robots/ur_description/urdf/ur5_robot.urdf
  srdf: package://example-robot-data/robots/ur_description/srdf/ur5.srdf
method:
  name: ap+
  d0: 0.1
  alpha: 100
  E_A_max: 7
  E_A_trans: 2
  kappa: 30
  epsilon: 10
  d_start: 0.03
  d_end: 0.02
  a_max: 20
  f_max: 150
  gamma: 8
scenarios: [../../../analysis/scenarios/ur5/ur5_full_torque.yaml]
scenario_duration: 1.0
experiments: {enabled: false}
falsification:
  scenarios: [../../../analysis/scenarios/ur5/ur5_falsify_control.yaml]
  optimizers: [random]
  budget: 4
  duration: 0.8
rate_sweep: {rates: [50, 1000], budget: 2, runs: 1, probe_runs: 1}
# A smoke test, far below the default evidence floor: lowered here, and the
# evidence says so ("a PASS is a smoke test, not a certification").
evidence_floor: {falsification_simulations: 2, falsification_horizon: 0.5, control_points: 1, suite_time: 0.5}
