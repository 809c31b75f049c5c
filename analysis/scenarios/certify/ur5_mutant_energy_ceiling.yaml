# A mutant of ur5_ap_plus.yaml: the energy ceiling above the bound
# (E_A_max = 13 J > alpha d0 = 10 J). certify must give FAIL. Paths are
# relative to this file; the UR5 is found through package:// as there.
name: ur5_mutant_energy_ceiling
seed: 1
robot:
  urdf: package://example-robot-data/robots/ur_description/urdf/ur5_robot.urdf
  srdf: package://example-robot-data/robots/ur_description/srdf/ur5.srdf
method:
  name: ap+
  d0: 0.1           # [m]: an eighth of the 0.85 m reach (the M545: 0.8 m of 7 m)
  alpha: 100        # [N]: V_c_hat = alpha d0 = 10 J; alpha |J^T e| + g within the efforts
  E_A_max: 13       # [J] > V_c_hat = 10 J: unsafe by design; certify must FAIL
  E_A_trans: 5      # [J]
  kappa: 30         # [N s/m]
  epsilon: 10       # [s/m]: omega_A = 0 once the closest points part at 0.1 m/s
  d_start: 0.03     # [m]
  d_end: 0.02       # [m]
  a_max: 20         # [m/s^2]
  f_max: 150        # [N m]: the largest effort limit
  gamma: 8
scenarios:
  - ../ur5/ur5_task_pd.yaml
  - ../ur5/ur5_joint_pd.yaml
  - ../ur5/ur5_full_torque.yaml
experiments:
  enabled: false    # the paper's three experiments are defined on the M545
falsification:
  scenarios: [../ur5/ur5_falsify_control.yaml]
  optimizers: [neldermead, random]
  runs: 1
  budget: 60
  control_points: 4
  effort_fraction: 0.5
  search_start: true
  init_samples: 1
  restart_after: 10
  initial_step: 1.0
  box_margin: 0.5
  coarse_restarts: 2
  saturation_weight: 0.05
rate_sweep:
  rates: [50, 100, 200, 500, 1000, 2000]   # [Hz]
  resolution: 0.2
  required_rate: 1000     # [Hz]
invariants:
  energy_rise_tolerance: 1.0e-4        # eigen-rk4 runs only; the others derive it per period
  limited_nominal_tolerance: 1.0e-9
  distance_agreement_tolerance: 1.0e-9
