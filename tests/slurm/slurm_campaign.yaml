# The campaign of the Slurm test (tests/slurm/slurm_campaign_test.sh): 4 loss levels on rotor 1
# x calm/turbulent x 3 seeds = 24 runs of 4 s, the onset sampled in [1, 2) s per point, so that
# grid values, sampled values and per-run seeds all have to come out the same in every shard.
name: slurm_test
base: ../../scenarios/paper/fault50.yaml
seed: 11
seeds: 3
set:
  duration_s: 4
grid:
  faults.0.loss: [0.0, 0.3, 0.5, 0.9]
  wind.dryden.enabled: [false, true]
sample:
  samples: 1
  keys:
    faults.0.t_start_s: {uniform: [1, 2]}
