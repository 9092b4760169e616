# ftc_indi through the complete loss of each rotor of the two hexarotors (issue 21 item 6), on the
# paper's helix with its Dryden turbulence, 20 seeds: 2 vehicles x 6 rotors x 20 seeds = 240
# flights of 40 s. What the controller sees: the true state with no delay (the ideal loop; the
# paper's IMU noise on the gyro and accelerometer).
#   rotorftc campaign campaigns/hexa_losses.yaml --out out/hexa_losses --jobs 2   (from the repository root)
# Expected from `rotorftc controllability`: PPNNPN keeps yaw after losing rotor 1-4 (ACAI with
# yaw 0.208) and spins after rotor 5 or 6 (-0.061); PNPNPN (hexa_x) spins after any (ACAI 0).
# Yaw kept or given up shows in yaw_rmse_rad (a spin: about 1.8 rad) and in events.csv.
name: hexa_losses
base: ../scenarios/paper/fault50.yaml
seed: 606
seeds: 20
set:
  controller.type: ftc_indi
  faults.0.loss: 1.0
grid:
  vehicle: [vehicles/hexa_ppnnpn.yaml, vehicles/hexa_x.yaml]  # relative to the working directory
  faults.0.rotor: [1, 2, 3, 4, 5, 6]
