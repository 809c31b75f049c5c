# The tune config of the resume test: tests/data/tune/quick.yaml with
# trade-off falsifications long enough (about a second per point) to kill
# the run between two points, and one thread, so that the points finish in
# order.
name: resume_tune
seed: 1
base: ../../../analysis/scenarios/exp2_narrow_passage.yaml
parameters:
  E_A_trans: {lower: 3000, upper: 7800}
  E_A_max: {lower: 5000, upper: 8000}
  d_end: {lower: 0.05, upper: 0.18}
constraints: {energy_margin: 500, energy_gap: 200, distance_gap: 0.02}
objectives:
  - {metric: position_access, target: 1.0, weight: 1.0}
  - {metric: speed_budget, target: 1.0, weight: 1.0}
prior_weight: 0.01
static: {samples: 300, voxel: 0.5}
paths: [../../../analysis/scenarios/exp3_scratching.yaml]
targets:
  - {name: passage_short, scenario: ../../../analysis/scenarios/exp2_narrow_passage.yaml, duration: 2, tolerance: 0.05}
solver: {max_iterations: 15, max_wall_s: 30, plant: eigen-rk-merson, threads: 1}
plot: {param: E_A_trans, points: 3}
falsify: {scenario: ../../../analysis/scenarios/mutants/ap_plus_control.yaml, budget: 2, duration: 0.5}
tradeoff: {margins: [3000, 2000, 1000, 500, 100], falsify_budget: 15, rates: [10]}
