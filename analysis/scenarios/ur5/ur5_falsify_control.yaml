# Falsification target on the UR5: correct AP+ (the UR5 parameters of
# docs/robots.md), the wrist a hand's width from the upper arm (d* = 0.17 m), a
# 1.5 s horizon. The falsifier replaces the nominal torques (and, with
# search_start, the start); it must not find a violation.
name: ur5_falsify_control
robot:
  urdf: package://example-robot-data/robots/ur_description/urdf/ur5_robot.urdf
  srdf: package://example-robot-data/robots/ur_description/srdf/ur5.srdf
duration: 1.5           # [s]
control_rate: 1000      # [Hz]
trace_rate: 100         # [Hz]
integrator: {type: rk-merson, accuracy: 1.0e-6, max_step: 0.001}
initial:
  q: [0, -1.57, 2.3, -2.0, 0, 0]   # pan, lift, elbow, wrist 1, 2, 3 [rad]
controller:
  type: torque_schedule
  schedule:
    interpolation: constant
    points:
      - {t: 0, f: [0, 0, 0, 0, 0, 0]}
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
