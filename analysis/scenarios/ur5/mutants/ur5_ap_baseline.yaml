# Mutant: the classic additive potential (AP) on the full-torque scenario.
# A spring of alpha d0 = 50 N at contact per pair is no match for the
# elbow's 150 N m: the wrist hits the upper arm (compare ../ur5_full_torque.yaml,
# the same run under AP+).
name: ur5_ap_baseline
robot:
  urdf: package://example-robot-data/robots/ur_description/urdf/ur5_robot.urdf
  srdf: package://example-robot-data/robots/ur_description/srdf/ur5.srdf
duration: 2             # [s]
control_rate: 1000      # [Hz]
trace_rate: 100         # [Hz]
integrator: {type: rk-merson, accuracy: 1.0e-6, max_step: 0.001}
initial:
  q: [0, -1.57, 0, -1.57, 0, 0]     # upright: d* = 0.28 m (upper arm, wrist 1)
controller:
  type: torque_schedule
  schedule:
    interpolation: constant
    points:
      - {t: 0, f: [0, 0, 150, 0, 0, 0]}   # [N m]: the elbow's effort limit
method:
  name: ap
  d0: 0.1           # [m], as AP+'s
  alpha: 500        # [N/m]: 50 N at contact
  kappa: 30         # [N s/m]
