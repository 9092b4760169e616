# The realistic preset (scenarios/realistic/, docs/sensing.md): every controller on the healthy
# helix at 10 m, flying on the EKF with motion capture, 20 seeds each: 100 flights of 40 s.
#   rotorftc campaign campaigns/realistic_healthy.yaml --out out/realistic_healthy --jobs 2
# Target (issue 20): position_rmse_m <= 0.05 for every controller.
name: realistic_healthy
base: ../scenarios/realistic/healthy.yaml
seed: 2020
seeds: 20
grid:
  controller.type: [indi_mrac, indi, ftc_indi, pid, ndi]
