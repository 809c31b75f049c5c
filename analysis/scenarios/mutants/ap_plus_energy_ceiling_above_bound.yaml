# Mutant for the falsifier (medium): AP+ with its energy ceiling E_A_max =
# 8300 J, 4% above the bound V_c_hat = alpha d0 = 10000 N * 0.8 m = 8000 J,
# which voids the guarantee of sec. 3.1 (the loader warns, it does not
# reject). The energy regulation still pulls E_A back towards 8300 J, so only
# a sustained push near the torque bounds carries E_A past V_c_hat (with
# 9000 J almost every random schedule does). The shovel starts above the
# right front wheel (as in experiment 1), with an open-loop torque schedule
# that the falsifier replaces.
name: ap_plus_energy_ceiling_above_bound
robot: builtin
duration: 2.5           # [s]
control_rate: 1000      # [Hz]
trace_rate: 100         # [Hz]
integrator: {type: rk-merson, accuracy: 1.0e-6, max_step: 0.001}
initial:
  q: [-0.41, 1.2172, -1.0082, -0.0067, -0.5966]
controller:
  type: torque_schedule
  schedule:
    interpolation: constant
    points:
      - {t: 0, f: [0, 0, 0, 0, 0]}
method:
  name: ap+
  E_A_max: 8300         # [J] > V_c_hat = 8000 J: unsafe by design
