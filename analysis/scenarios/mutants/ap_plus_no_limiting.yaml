# Mutant for the falsifier: AP+ without the limiting of the nominal command
# (stages 1 and 2, eqs. 23-28): f_o passes unlimited even above E_A,max.
name: ap_plus_no_limiting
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
  enable_limiting: false  # no limiting of the nominal command (eqs. 23-28)
