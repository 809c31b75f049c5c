# Experiment 2 of the paper's comparison, "steering through a narrow
# passage": the shovel point is lowered in front of the machine and then
# pulled back along the machine's centre line (y = 0) into the space between
# the two front legs, ending 0.45 m below the base frame and 0.75 m in front
# of the chassis' front face. There the shovel is 0.25-0.45 m from the
# chassis and from either leg: every piece of the passage is within the
# potentials' range d0 = 0.8 m.
# `apverify experiment 2` runs this file with AP and with AP+ (Table 1
# parameters, the defaults); the method below is what `simulate` uses.
name: exp2_narrow_passage
robot: builtin
duration: 12            # [s]
control_rate: 1000      # [Hz]
trace_rate: 100         # [Hz]
integrator: {type: rk-merson, accuracy: 1.0e-6, max_step: 0.001}
initial:
  # The shovel point at (3.4, 0, 0.6) m, d* = 0.73 m (shovel-wheel).
  q: [0.0824, 0.8713, -0.7543, 0.3124, -0.6162]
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
      - {t: 0, p: [3.4, 0.0, 0.6]}
      - {t: 1, p: [3.4, 0.0, 0.6]}
      - {t: 3, p: [3.1, 0.0, -0.3]}
      - {t: 8, p: [1.75, 0.0, -0.45]}
method:
  name: ap+
