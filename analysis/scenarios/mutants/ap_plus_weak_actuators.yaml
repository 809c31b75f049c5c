# Mutant for the falsifier: correct AP+ parameters, but every actuator limit
# scaled to 15% of the M545's (actuator_scale). The actuators can still hold
# the start posture against gravity, but not always brake the arm when the
# module asks: its forces saturate and the arm reaches the wheel. The
# guarantee assumes feasible forces, so these violations are "assumption"
# violations, not counterexamples to the guarantee. The falsifier's torque
# box shrinks with the limits.
name: ap_plus_weak_actuators
robot: builtin
duration: 2.5           # [s]
control_rate: 1000      # [Hz]
trace_rate: 100         # [Hz]
actuator_scale: 0.15    # of every joint's effort limit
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
