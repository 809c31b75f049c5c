# Tuning AP+ on the built-in M545 for workspace reachability:
# `apverify tune analysis/scenarios/tune/m545_tune.yaml --out out/tune`.
# Starts from the base scenario's parameters (Table 1) and moves E_A_trans,
# E_A_max and d_end within the bounds below, keeping the guarantee's
# preconditions (E_A_max <= alpha d0 - energy_margin = 7500 J with alpha,
# d0 of Table 1; E_A_trans <= E_A_max - energy_gap; d_end <= d_start -
# distance_gap). Objectives: the fraction of shovel positions accessible
# statically (d* > d_end and V_A < E_A_trans) and the speed budget along the
# reference paths of experiments 2 and 3 (both closed-form: the fit takes
# seconds). The targets (deeper in experiment 2's narrow passage than its own
# end point: the nominal path comes within d* = 0.12 m and 0.07 m of the
# chassis there; with Table 1 AP+ stops near d_end = 0.144 m, 19 mm and 65 mm
# short) and the lag case are measured before and after, on the fast plant
# (solver.plant); m545_tune_dynamic.yaml fits them as objectives.
# The trade-off refits at each energy margin of `tradeoff.margins` (and at
# constraints.energy_margin, the chosen point), measures every metric and
# falsifies each fit with the same 16 random inputs at the scenario's 1 kHz
# and at 50-500 Hz. The boxes reach up to V_c_hat = alpha d0 = 8000 J so that
# the margin, not a box, bounds E_A_max (the main fit is the same as with
# the boxes at 7300 / 7500 J).
name: m545_tune
seed: 1
base: ../exp2_narrow_passage.yaml
parameters:
  E_A_trans: {lower: 3000, upper: 7800}
  E_A_max: {lower: 5000, upper: 8000}
  d_end: {lower: 0.05, upper: 0.18}
constraints: {energy_margin: 500, energy_gap: 200, distance_gap: 0.02}
objectives:
  - {metric: position_access, target: 1.0, weight: 1.0}
  - {metric: speed_budget, target: 1.0, weight: 1.0}
prior_weight: 0.01
static: {samples: 2000, voxel: 0.25}
paths: [../exp2_narrow_passage.yaml, ../exp3_scratching.yaml]
targets:
  - {name: passage_1.60, scenario: ../exp2_narrow_passage.yaml, p: [1.60, 0.0, -0.45], duration: 9, tolerance: 0.01}
  - {name: passage_1.55, scenario: ../exp2_narrow_passage.yaml, p: [1.55, 0.0, -0.45], duration: 9, tolerance: 0.02}
lag:
  - {name: scratching, scenario: ../exp3_scratching.yaml, duration: 10, tolerance: 0.05}
smoothing: {distance: 0.02, energy: 200, error: 0.25}
solver: {max_iterations: 25, fd_step: 0.02, max_wall_s: 30, plant: eigen-rk-merson, threads: 2}
plot: {param: E_A_trans, points: 9}
falsify: {scenario: ../mutants/ap_plus_control.yaml, budget: 20}
tradeoff: {margins: [3000, 2000, 1500, 1000, 500, 250, 100], falsify_budget: 16, rates: [50, 100, 200, 500]}
