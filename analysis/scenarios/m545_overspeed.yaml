# The arm starts too fast: the boom swings down at 1.45 rad/s from the posture
# above the right front wheel, so E_A = T = 7746 J > E_A,max = 6800 J at t = 0
# (avoidance zone). The nominal command is zero: AP+ must cut it (f_o^L = 0,
# eqs. 18-19) and dissipate until E_A < E_A,max (eqs. 20-22), keeping
# E_A < V_c_hat and d* > 0 while the shovel approaches the wheel.
name: m545_overspeed
robot: builtin
duration: 3             # [s]
control_rate: 1000      # [Hz]
trace_rate: 100         # [Hz]
initial:
  q: [-0.41, 1.2172, -1.0082, -0.0067, -0.5966]
  qdot: [0, -1.45, 0, 0, 0]   # [rad/s]
controller:
  type: torque_schedule
  schedule:
    interpolation: constant
    points:
      - {t: 0, f: [0, 0, 0, 0, 0]}
method:
  name: ap+
