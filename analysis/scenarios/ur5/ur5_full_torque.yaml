# Full torque into a self-collision (the UR5's experiment 1): from the
# upright arm, the elbow's full 150 N m folds the forearm back until the
# wrist meets the upper arm, the other joints commanded nothing. Without a
# safety module, or with AP (mutants/ur5_ap_baseline.yaml), the wrist hits
# the upper arm within 0.1 s; AP+ keeps E_A below alpha d0 and the arm apart.
name: ur5_full_torque
robot:
  urdf: package://example-robot-data/robots/ur_description/urdf/ur5_robot.urdf
  srdf: package://example-robot-data/robots/ur_description/srdf/ur5.srdf
duration: 2             # [s]
control_rate: 1000      # [Hz]
trace_rate: 100         # [Hz]
integrator: {type: rk-merson, accuracy: 1.0e-6, max_step: 0.001}
initial:
  q: [0, -1.57, 0, -1.57, 0, 0]     # upright: d* = 0.28 m (upper arm, wrist 1)
controller:
  type: torque_schedule
  schedule:
    interpolation: constant
    points:
      - {t: 0, f: [0, 0, 150, 0, 0, 0]}   # [N m]: the elbow's effort limit
method:
  name: ap+
  d0: 0.1           # [m]
  alpha: 100        # [N]: V_c_hat = alpha d0 = 10 J
  E_A_max: 7        # [J] < V_c_hat
  E_A_trans: 5      # [J]
  kappa: 30         # [N s/m]
  epsilon: 10       # [s/m]
  d_start: 0.03     # [m]
  d_end: 0.02       # [m]
  a_max: 20         # [m/s^2]
  f_max: 150        # [N m]
  gamma: 8
