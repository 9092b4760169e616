# A small campaign for demos and tests: 3 loss levels on rotor 1 x calm/turbulent x 2 seeds,
# 5 s flights with the fault at 2 s (12 runs, a few seconds on one core).
name: quick
base: ../scenarios/paper/fault50.yaml
seed: 7
seeds: 2
set:
  duration_s: 5
  faults.0.t_start_s: 2.0
grid:
  faults.0.loss: [0.0, 0.5, 0.95]
  wind.dryden.enabled: [false, true]
