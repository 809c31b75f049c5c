# The paper's setting: the shovel point tracks a few world waypoints in free
# space (in the arm's vertical plane, y = -0.28 m) under the task-space PD
# controller, with AP+ (Table 1 defaults) after it.
name: m545_task_pd
robot: builtin
duration: 10            # [s]
control_rate: 1000      # [Hz]
trace_rate: 100         # [Hz]
integrator: {type: rk-merson, accuracy: 1.0e-6, max_step: 0.001}
initial:
  q: [0, 0.5, -0.2, 0.3, -0.6]   # cabin_turn, boom, dipper [rad], telescope [m], shovel [rad]
  qdot: [0, 0, 0, 0, 0]
controller:
  type: task_pd
  body: shovel
  point: [0.35, -0.3, 0]  # the shovel's centre of mass, in its body frame [m]
  kp: 16                  # [1/s^2]
  kd: 8                   # [1/s]
  null_kp: 4              # [1/s^2]; posture omitted: the initial q is held
  null_kd: 4              # [1/s]
  dls_damping: 0.05       # [m]
  reference:
    interpolation: pchip
    waypoints:
      - {t: 0, p: [4.53, -0.28, 0.0]}
      - {t: 3, p: [4.0, -0.28, 0.5]}
      - {t: 6, p: [4.9, -0.28, 0.35]}
      - {t: 9, p: [4.53, -0.28, 0.0]}
method:
  name: ap+
