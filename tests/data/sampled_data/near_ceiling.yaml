# The falsification control case with E_A,max within 200 J of V_c_hat = 8000 J
# (docs/sampled_data.md): falsified at 1 kHz by the benchmark search.
name: near_ceiling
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
  E_A_trans: 7500      # [J]
  E_A_max: 7800        # [J]: 200 J below V_c_hat
