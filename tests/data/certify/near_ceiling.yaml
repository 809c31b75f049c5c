# E_A,max within 200 J of V_c_hat = 8000 J: legal for eq. 11, but one period
# of the held command at 1 kHz can carry E_A past V_c_hat. The sampled-data
# precondition (docs/sampled_data.md) flags it before any simulation.
name: near_ceiling
seed: 7
robot: builtin
method: {name: ap+, E_A_trans: 7500, E_A_max: 7800}
scenarios: [../../../analysis/scenarios/m545_torque_schedule.yaml]
scenario_duration: 0.5
experiments: {enabled: false}
falsification:
  scenarios: [../sampled_data/near_ceiling.yaml]
  optimizers: [random]
  budget: 2
  duration: 0.5
rate_sweep: {rates: [1000], budget: 2, runs: 1, probe_runs: 1}
evidence_floor: {falsification_simulations: 2, falsification_horizon: 0.5, control_points: 1, suite_time: 0.5}
