# The default certification: the built-in M545 with AP+ and the Table 1
# parameters. `apverify certify` (no argument) runs this file; paths are
# relative to it. Sized to finish within a few minutes on 2 cores.
name: m545_ap_plus
seed: 1                   # master seed: every random choice derives from it
robot: builtin
method:
  name: ap+               # Table 1 defaults; set d0, alpha, E_A_max, ... here to certify others
scenarios:                # closed-loop runs, each monitored at every control tick
  - ../m545_task_pd.yaml
  - ../m545_joint_pd.yaml
  - ../m545_torque_schedule.yaml
  - ../m545_overspeed.yaml      # starts above E_A,max: exercises dissipation and limiting
experiments:
  enabled: true           # the three comparison experiments, AP against AP+
falsification:            # adversarial nominal torque schedules
  scenarios: [../mutants/ap_plus_control.yaml]   # start posture near the chassis, 2.5 s
  optimizers: [neldermead, random]   # random also gives the Clopper-Pearson bound
  runs: 1
  budget: 60              # simulations per run
  control_points: 4
  effort_fraction: 0.5    # torque box: gravity holding +- 50 % of the actuator limits
  search_start: true      # and the start: anywhere in the safe start set
  # Nelder-Mead as in the falsification benchmark: coarse to fine, restarts.
  init_samples: 1
  restart_after: 10
  initial_step: 1.0
  box_margin: 0.5
  coarse_restarts: 2
  saturation_weight: 0.05
rate_sweep:               # the control-rate search (docs/certification.md, step 5)
  rates: [50, 100, 200, 500, 1000, 2000]   # [Hz]; then bisection at the boundary
  runs: 4                 # independent runs per rate (even: the benchmark preset from the start;
  probe_runs: 8           #   odd: this plan's search with the start); bisection probes; self-check 2x
  budget: 300             # simulations per run (the benchmark's); each stops at its first violation
  resolution: 0.2         # stop when slow / fast rate <= 1.2
  required_rate: 1000     # [Hz] the controller's rate: a violation there or faster fails
distance_bound:           # d* between the ticks (docs/distance_bound.md)
  refine_budget: 20000    # d* samples per run the refinement may spend where the bound is <= 0
  acceleration_margin: 2  # kappa of assumption A3
invariants:
  energy_rise_tolerance: 1.0e-4        # x V_c_hat per tick above E_A,max, eigen-rk4 runs only (others: derived)
  limited_nominal_tolerance: 1.0e-9    # |f_o^L| above E_A,max [N, N m]
  distance_agreement_tolerance: 1.0e-9 # |d*_fast - d*_exact| [m]
