# Joint-space PD with gravity compensation: the arm slews and reaches up and
# back along a pchip joint reference, with AP+ after the controller.
name: m545_joint_pd
robot: builtin
duration: 10            # [s]
control_rate: 1000      # [Hz]
trace_rate: 100         # [Hz]
initial:
  q: [0, 0.5, -0.2, 0.3, -0.6]
controller:
  type: joint_pd
  # About 36 and 12 times the mass matrix's diagonal at the start (6 rad/s).
  kp: [8.0e5, 5.0e5, 1.5e5, 2.5e4, 6.0e3]   # [N m/rad], telescope [N/m]
  kd: [2.8e5, 1.75e5, 5.0e4, 8.0e3, 1.8e3]  # [N m s/rad], telescope [N s/m]
  gravity_compensation: true
  reference:
    interpolation: pchip
    waypoints:
      - {t: 0, q: [0, 0.5, -0.2, 0.3, -0.6]}
      - {t: 4, q: [0.3, 0.7, -0.4, 0.8, -0.5]}
      - {t: 8, q: [0, 0.5, -0.2, 0.3, -0.6]}
method:
  name: ap+
