# Mutant: the UR5 control case with the energy ceiling above the bound
# (E_A_max = 13 J > alpha d0 = 10 J): the falsifier must find a violation.
name: ur5_energy_ceiling_above_bound
robot:
  urdf: package://example-robot-data/robots/ur_description/urdf/ur5_robot.urdf
  srdf: package://example-robot-data/robots/ur_description/srdf/ur5.srdf
duration: 1.5           # [s]
control_rate: 1000      # [Hz]
trace_rate: 100         # [Hz]
integrator: {type: rk-merson, accuracy: 1.0e-6, max_step: 0.001}
initial:
  q: [0, -1.57, 2.3, -2.0, 0, 0]   # pan, lift, elbow, wrist 1, 2, 3 [rad]
controller:
  type: torque_schedule
  schedule:
    interpolation: constant
    points:
      - {t: 0, f: [0, 0, 0, 0, 0, 0]}
method:
  name: ap+
  d0: 0.1           # [m]
  alpha: 100        # [N]: V_c_hat = alpha d0 = 10 J
  E_A_max: 13       # [J] > V_c_hat = 10 J: unsafe by design
  E_A_trans: 5      # [J]
  kappa: 30         # [N s/m]
  epsilon: 10       # [s/m]
  d_start: 0.03     # [m]
  d_end: 0.02       # [m]
  a_max: 20         # [m/s^2]
  f_max: 150        # [N m]
  gamma: 8
