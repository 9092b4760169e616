# The realistic preset: ftc_indi through a 50% and a complete loss of each rotor at t = 10 s,
# EKF + motion capture, 20 seeds: 4 rotors x 2 losses x 20 seeds = 160 flights of 40 s.
#   rotorftc campaign campaigns/realistic_faults.yaml --out out/realistic_faults --jobs 2
# Targets (issue 20): 50%: position_rmse_after_fault_m <= 0.1; complete: every flight completes,
# position_rmse_settled_m <= 0.2, max_altitude_loss_m <= 5.
name: realistic_faults
base: ../scenarios/realistic/fault50.yaml
seed: 2021
seeds: 20
grid:
  faults.0.rotor: [1, 2, 3, 4]
  faults.0.loss: [0.5, 1.0]
