# Mutant for the falsifier: AP+ without the damping f_D (enable_damping
# false) and with omega_A held at 1 (hold_omega_one true), so the potential
# force is never suppressed while the closest points separate: energy is no
# longer dissipated and the guarantee is void. The shovel starts above the
# right front wheel (as in experiment 1), with an open-loop torque schedule
# that the falsifier replaces.
name: mutant_no_damping_hold_omega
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
  enable_damping: false
  hold_omega_one: true
