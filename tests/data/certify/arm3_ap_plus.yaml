# Certification of AP+ on the project's small planar arm (tests/data/arm3/):
# three revolute joints, 4.5 kg moving, efforts 40, 20, 10 N m. The rate
# search as the default config runs it (bench/rate_boundary_bench). Paths are
# relative to this file.
name: arm3_ap_plus
seed: 1
robot: {urdf: ../arm3/arm3.urdf}
method:
  name: ap+
  d0: 0.1           # [m]
  alpha: 50         # [N]: V_c_hat = 5 J
  E_A_max: 3.5      # [J]
  E_A_trans: 1.0    # [J]
  kappa: 10         # [N s/m]
  epsilon: 10       # [s/m]
  d_start: 0.03     # [m]
  d_end: 0.02       # [m]
  a_max: 20         # [m/s^2]
  f_max: 60         # [N m]
  gamma: 8
scenarios:
  - ../arm3/arm3_joint_pd.yaml
experiments:
  enabled: false    # defined on the M545
falsification:
  scenarios: [../arm3/arm3_falsify_control.yaml]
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
