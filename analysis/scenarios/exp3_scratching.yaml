# Experiment 3 of the paper's comparison, "scratching": the cabin turns from
# +0.05 rad to -1.05 rad (right) with the shovel low (its point 0.0 m above
# the base frame) and the boom not extended far enough (shovel extension
# x_S = 3.65 m, kept constant by the reference): near cabin_turn = -0.41 rad
# the shovel's inner edge would graze the right front wheel (d* = 0 there
# on the reference), so a small avoiding motion is needed.
# The reference is the circle of radius 3.65 m in the boom's plane (0.28 m
# right of the slewing axis), sampled every 0.1 rad and interpolated.
# `apverify experiment 3` runs this file with AP and with AP+ (Table 1
# parameters, the defaults); the method below is what `simulate` uses.
name: exp3_scratching
robot: builtin
duration: 13            # [s]
control_rate: 1000      # [Hz]
trace_rate: 100         # [Hz]
integrator: {type: rk-merson, accuracy: 1.0e-6, max_step: 0.001}
initial:
  # The shovel point at (3.659, -0.097, 0.0) m, d* = 0.60 m (shovel-wheel).
  q: [0.05, 0.6617, -0.6064, 0.4383, -0.6008]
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
      - {t: 0.000, p: [3.6594, -0.0972, 0.0]}
      - {t: 1.000, p: [3.6594, -0.0972, 0.0]}
      - {t: 1.727, p: [3.6314, -0.4621, 0.0]}
      - {t: 2.455, p: [3.5672, -0.8223, 0.0]}
      - {t: 3.182, p: [3.4673, -1.1743, 0.0]}
      - {t: 3.909, p: [3.3327, -1.5146, 0.0]}
      - {t: 4.636, p: [3.1648, -1.8397, 0.0]}
      - {t: 5.364, p: [2.9654, -2.1465, 0.0]}
      - {t: 6.091, p: [2.7363, -2.4318, 0.0]}
      - {t: 6.818, p: [2.4798, -2.6929, 0.0]}
      - {t: 7.545, p: [2.1986, -2.9270, 0.0]}
      - {t: 8.273, p: [1.8954, -3.1318, 0.0]}
      - {t: 9.000, p: [1.5733, -3.3054, 0.0]}
method:
  name: ap+
