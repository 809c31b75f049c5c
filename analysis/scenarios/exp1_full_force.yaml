# Experiment 1 of the paper's comparison, "driving with full force into a
# collision": the cabin faces the right front wheel (cabin_turn -0.41 rad puts
# the boom's plane over the wheel's hub) and the reference of the shovel point
# goes straight down, within 1.2 s, from 1.5 m above the base frame to 1.5 m
# below it (0.55 m below the ground), far past the height (0.6 m) at which the
# shovel touches the wheel: the operator
# deliberately drives the shovel into the wheel and keeps pushing.
# `apverify experiment 1` runs this file with AP and with AP+ (Table 1
# parameters, the defaults); the method below is what `simulate` uses.
name: exp1_full_force
robot: builtin
duration: 8             # [s]
control_rate: 1000      # [Hz]
trace_rate: 100         # [Hz]
integrator: {type: rk-merson, accuracy: 1.0e-6, max_step: 0.001}
initial:
  # The shovel point at (2.385, -1.342, 1.5) m, d* = 0.92 m (shovel-wheel).
  q: [-0.41, 1.2172, -1.0082, -0.0067, -0.5966]
  qdot: [0, 0, 0, 0, 0]
controller:
  type: task_pd           # the same controller and gains in all three experiments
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
      - {t: 0, p: [2.385, -1.342, 1.5]}
      - {t: 1, p: [2.385, -1.342, 1.5]}
      - {t: 2.2, p: [2.385, -1.342, -1.5]}
method:
  name: ap+
