# An open-loop schedule of generalized forces, what a falsifier drives: the
# gravity-holding forces of the initial posture plus a slewing torque pulse
# (+15 kN m, then -15 kN m) on the cabin, with AP+ after it.
name: m545_torque_schedule
robot: builtin
duration: 4             # [s]
control_rate: 1000      # [Hz]
trace_rate: 100         # [Hz]
initial:
  q: [0, 0.5, -0.2, 0.3, -0.6]
controller:
  type: torque_schedule
  schedule:
    interpolation: linear
    points:   # f: [N m] for the revolute dofs, [N] for the telescope
      - {t: 0, f: [0, 41542, 8814, -5998, 1227]}
      - {t: 1, f: [15000, 41542, 8814, -5998, 1227]}
      - {t: 2, f: [-15000, 41542, 8814, -5998, 1227]}
      - {t: 3, f: [0, 41542, 8814, -5998, 1227]}
method:
  name: ap+
