name: tiny
base: ../scenarios/paper/fault50.yaml
set:
  duration_s: 2
seeds: 2
grid:
  faults.0.loss: [0.1, 0.2]
sample:
  samples: 2
  keys:
    wind.mean_W_mps.0: {uniform: [0, 2]}
