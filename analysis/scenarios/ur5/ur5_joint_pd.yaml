# The UR5 under joint-space PD through three postures, with AP+ after it:
# the elbow folds until the wrist is within d0 of the upper arm, so the
# potential and the damping act on a nominal motion.
name: ur5_joint_pd
robot:
  urdf: package://example-robot-data/robots/ur_description/urdf/ur5_robot.urdf
  srdf: package://example-robot-data/robots/ur_description/srdf/ur5.srdf
duration: 8             # [s]
control_rate: 1000      # [Hz]
trace_rate: 100         # [Hz]
integrator: {type: rk-merson, accuracy: 1.0e-6, max_step: 0.001}
initial:
  q: [0, -1.57, 1.57, -1.57, -1.57, 0]
controller:
  type: joint_pd
  # Stiffness about 100 to 400 times the mass matrix's diagonal (10 to 20 rad/s).
  kp: [400, 400, 200, 20, 20, 5]     # [N m/rad]
  kd: [40, 40, 20, 2, 2, 0.5]        # [N m s/rad]
  gravity_compensation: true
  reference:
    interpolation: pchip
    waypoints:
      - {t: 0, q: [0, -1.57, 1.57, -1.57, -1.57, 0]}
      - {t: 3, q: [0.8, -1.2, 2.6, -2.4, -1.57, 0.5]}
      - {t: 6, q: [0, -1.57, 1.57, -1.57, -1.57, 0]}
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
