# The realistic preset with GPS (10 Hz, 0.3 m / 0.5 m, 100 ms) instead of motion capture: every
# controller on the healthy helix, and ftc_indi through the complete loss of rotor 1, 20 seeds.
# Rows with controller.type != ftc_indi and loss 1 are flown too (they are the other
# controllers' complete loss). 5 controllers x 2 losses x 20 seeds = 200 flights.
#   rotorftc campaign campaigns/realistic_gps.yaml --out out/realistic_gps --jobs 2
# Targets (issue 20): healthy position_rmse_m <= 1; ftc_indi completes the complete loss.
name: realistic_gps
base: ../scenarios/realistic/gps_complete_loss.yaml
seed: 2022
seeds: 20
grid:
  controller.type: [indi_mrac, indi, ftc_indi, pid, ndi]
  faults.0.loss: [0.0, 1.0]
