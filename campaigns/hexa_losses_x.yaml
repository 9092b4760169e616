# ftc_indi through the complete loss of each rotor of vehicles/hexa_x.yaml (issue 21 item 6), on
# the paper's helix with its Dryden turbulence, 20 seeds: 6 rotors x 20 seeds = 120 flights of
# 40 s. What the controller sees: the true state with no delay (the ideal loop; the IMU's noise
# on the gyro and accelerometer). Yaw kept or given up: each run's events.csv
# (reduced_attitude) and log.csv (psi_rad), kept with --keep-logs all (docs/ftc.md section 6).
#   rotorftc campaign campaigns/hexa_losses_x.yaml --out out/hexa_x --jobs 2 --keep-logs all
name: hexa_losses_x
base: ../scenarios/ftc/hexa_x_complete_loss.yaml
seed: 606
seeds: 20
grid:
  faults.0.rotor: [1, 2, 3, 4, 5, 6]
