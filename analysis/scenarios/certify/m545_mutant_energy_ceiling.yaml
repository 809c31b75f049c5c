# A deliberately unsafe certification: AP+ with E_A,max above the energy bound
# V_c_hat = alpha d0 = 10000 N * 0.8 m = 8000 J, so the energy regulation no longer keeps E_A
# below it. certify must give a failing verdict and check must exit 1.
name: m545_mutant_energy_ceiling
seed: 1
robot: builtin
method:
  name: ap+
  E_A_max: 9000            # [J] > V_c_hat: breaks the guarantee's precondition
scenarios:
  - ../m545_torque_schedule.yaml
experiments:
  enabled: false
falsification:
  scenarios: [../mutants/ap_plus_control.yaml]
  optimizers: [random]
  runs: 1
  budget: 20
rate_sweep:
  rates: [100, 1000]
  budget: 4
