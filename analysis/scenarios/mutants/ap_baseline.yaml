# Mutant for the falsifier: the classic additive-potential method (AP), which
# has no guarantee: a strong enough nominal command drives through its
# springs. Same start as the other mutants (shovel above the right front
# wheel); the falsifier replaces the torque schedule.
name: ap_baseline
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
  name: ap
