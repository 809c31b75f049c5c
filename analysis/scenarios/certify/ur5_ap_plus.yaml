# Certification of AP+ on a UR5 arm (6 revolute joints, 21 kg, efforts 150 and
# 28 N m) from its URDF and SRDF: the example-robot-data description, found
# through package:// (give --package-path DIR, DIR holding
# example-robot-data/, or set ROS_PACKAGE_PATH). The parameters are chosen
# for the arm's size and actuators; docs/robots.md gives the reasoning. Paths
# are relative to this file.
name: ur5_ap_plus
seed: 1
robot:
  urdf: package://example-robot-data/robots/ur_description/urdf/ur5_robot.urdf
  srdf: package://example-robot-data/robots/ur_description/srdf/ur5.srdf
method:
  name: ap+
  d0: 0.1           # [m]: an eighth of the 0.85 m reach (the M545: 0.8 m of 7 m)
  alpha: 100        # [N]: V_c_hat = alpha d0 = 10 J; alpha |J^T e| + g within the efforts
  E_A_max: 7        # [J] < V_c_hat, margin 3 J; 10x the kinetic energy of the task runs
  E_A_trans: 2      # [J]: the sampled-data precondition at 1 kHz (docs/sampled_data.md; 5 J fails it)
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
