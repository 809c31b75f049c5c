# Tuning AP+ on the built-in M545 for dynamic reachability, a simulated
# metric: `apverify tune analysis/scenarios/tune/m545_tune_dynamic.yaml
# --out out/tune_dynamic`.
# The targets lie deeper in experiment 2's narrow passage than its own end
# point (the nominal path comes within d* = 0.12 m and 0.07 m of the chassis
# there; with Table 1 AP+ stops near d_end = 0.144 m, 19 mm and 65 mm short);
# the lag case is experiment 3 ("scratching"), whose lag lies between 3 s and
# 7 s (after 7.5 s d* > 0.5 m and the error stays near 0.01 m), so its
# horizon is 8 s instead of 13 s. Each metric evaluation runs the two
# targets and the lag case, in parallel, on the fast plant (solver.plant);
# the follow-up falsification runs on its scenario's own (Simbody) plant.
# Bounds and preconditions as in m545_tune.yaml.
name: m545_tune_dynamic
seed: 1
base: ../exp2_narrow_passage.yaml
parameters:
  E_A_trans: {lower: 3000, upper: 7300}
  E_A_max: {lower: 5000, upper: 7500}
  d_end: {lower: 0.05, upper: 0.18}
constraints: {energy_margin: 500, energy_gap: 200, distance_gap: 0.02}
objectives:
  - {metric: dynamic_reach, target: 1.0, weight: 1.0}
  - {metric: tracking_lag, target: 0.0, weight: 0.1}
prior_weight: 0.01
static: {samples: 2000, voxel: 0.25}
paths: [../exp2_narrow_passage.yaml, ../exp3_scratching.yaml]
targets:
  - {name: passage_1.60, scenario: ../exp2_narrow_passage.yaml, p: [1.60, 0.0, -0.45], duration: 9, tolerance: 0.01}
  - {name: passage_1.55, scenario: ../exp2_narrow_passage.yaml, p: [1.55, 0.0, -0.45], duration: 9, tolerance: 0.02}
lag:
  - {name: scratching, scenario: ../exp3_scratching.yaml, duration: 8, tolerance: 0.05}
smoothing: {distance: 0.02, energy: 200, error: 0.5}
solver: {max_iterations: 25, fd_step: 0.02, max_wall_s: 30, plant: eigen-rk-merson, threads: 2}
plot: {param: d_end, points: 9}
falsify: {scenario: ../mutants/ap_plus_control.yaml, budget: 20}
