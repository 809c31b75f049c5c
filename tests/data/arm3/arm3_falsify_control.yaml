# Falsification target on the project's small planar arm (arm3.urdf): correct
# AP+, the hand folded towards the base (d* = 0.178 m), a 1.5 s horizon. The
# falsifier replaces the nominal torques (and, with search_start, the start).
name: arm3_falsify_control
robot: {urdf: arm3.urdf}
duration: 1.5           # [s]
control_rate: 1000      # [Hz]
trace_rate: 100         # [Hz]
integrator: {type: rk-merson, accuracy: 1.0e-7, max_step: 0.001}
initial:
  q: [0, 1.6, 1.6]      # shoulder, elbow, wrist [rad]
controller:
  type: torque_schedule
  schedule:
    interpolation: constant
    points:
      - {t: 0, f: [0, 0, 0]}
method:
  name: ap+
  d0: 0.1           # [m]
  alpha: 50         # [N]: V_c_hat = alpha d0 = 5 J
  E_A_max: 3.5      # [J] < V_c_hat
  E_A_trans: 1.0    # [J]
  kappa: 10         # [N s/m]
  epsilon: 10       # [s/m]
  d_start: 0.03     # [m]
  d_end: 0.02       # [m]
  a_max: 20         # [m/s^2]
  f_max: 60         # [N m]: the largest effort limit
  gamma: 8
