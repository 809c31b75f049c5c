# Mutant for the falsifier (hard): correct AP+ parameters, but the module
# sampled at 120 Hz with a zero-order hold. Between ticks the held command
# keeps pushing, so the continuous-time energy argument only nearly holds:
# at 10 Hz (ap_plus_low_rate) almost any schedule breaks it, at 120 Hz only
# a few narrow pushes towards the right front wheel do.
name: ap_plus_moderate_rate
robot: builtin
duration: 2.5           # [s]
control_rate: 120       # [Hz]: a little too slow for the continuous-time argument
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
