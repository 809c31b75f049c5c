# The small planar arm folding its hand towards the base and back under a
# joint PD with gravity compensation, AP+ after it.
name: arm3_joint_pd
robot: {urdf: arm3.urdf}
duration: 6             # [s]
control_rate: 1000      # [Hz]
trace_rate: 100         # [Hz]
integrator: {type: rk-merson, accuracy: 1.0e-7, max_step: 0.001}
initial:
  q: [0, 0.5, 0.5]
controller:
  type: joint_pd
  kp: [200, 100, 40]     # [N m/rad]
  kd: [20, 10, 4]        # [N m s/rad]
  gravity_compensation: true
  reference:
    interpolation: pchip
    waypoints:
      - {t: 0, q: [0, 0.5, 0.5]}
      - {t: 2, q: [0, 1.9, 1.9]}
      - {t: 4, q: [0, 0.5, 0.5]}
      - {t: 6, q: [0.4, 0.8, 0.2]}
method:
  name: ap+
  d0: 0.1
  alpha: 50
  E_A_max: 3.5
  E_A_trans: 1.0
  kappa: 10
  epsilon: 10
  d_start: 0.03
  d_end: 0.02
  a_max: 20
  f_max: 60
  gamma: 8
