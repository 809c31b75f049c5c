# The UR5 under task-space tracking in free space: the tool flange (wrist_3)
# visits a few points in front of the arm under the task-space PD controller,
# with AP+ after it (the UR5 parameters of docs/robots.md).
name: ur5_task_pd
robot:
  urdf: package://example-robot-data/robots/ur_description/urdf/ur5_robot.urdf
  srdf: package://example-robot-data/robots/ur_description/srdf/ur5.srdf
duration: 6             # [s]
control_rate: 1000      # [Hz]
trace_rate: 100         # [Hz]
integrator: {type: rk-merson, accuracy: 1.0e-6, max_step: 0.001}
initial:
  q: [0, -1.57, 1.57, -1.57, -1.57, 0]   # pan, lift, elbow, wrist 1, 2, 3 [rad]
controller:
  type: task_pd
  body: wrist_3_link
  point: [0, 0.0823, 0]   # the tool flange (tool0), in the wrist_3 frame [m]
  kp: 16                  # [1/s^2]
  kd: 8                   # [1/s]
  null_kp: 4              # [1/s^2]; posture omitted: the initial q is held
  null_kd: 4              # [1/s]
  dls_damping: 0.05       # [m]
  reference:
    interpolation: pchip
    waypoints:
      - {t: 0, p: [0.487, 0.109, 0.432]}
      - {t: 2, p: [0.35, 0.35, 0.5]}
      - {t: 4, p: [0.5, -0.2, 0.3]}
      - {t: 5.5, p: [0.487, 0.109, 0.432]}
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
