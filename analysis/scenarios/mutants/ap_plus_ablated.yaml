# Mutant for the falsifier: AP+ with three ablations, no damping f_D
# (enable_damping false, eq. 17), omega_A held at 1 (hold_omega_one true,
# eq. 16) and no limiting stages (enable_limiting false, eqs. 23-28). The
# last removes the energy regulation nu(lambda_E) of eq. (28), so the
# nominal forces keep adding energy past E_A_max and the guarantee is void.
# (Damping and omega_A alone are not enough: with the limiting in place E_A
# stays below E_A_max = 6800 J < V_c_hat = 8000 J, the falsifier finds rho
# about 0.16 within 30 simulations.) The shovel starts above the right
# front wheel (as in experiment 1), with an open-loop torque schedule that
# the falsifier replaces.
name: ap_plus_ablated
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
  enable_limiting: false
