# The smallest gyro range at which ftc_indi survives the complete loss of rotor 1 on the
# realistic preset (docs/sensing.md): 9 ranges x 20 seeds = 180 flights of 25 s.
#   rotorftc campaign campaigns/gyro_range.yaml --out out/gyro_range --jobs 2
name: gyro_range
base: ../scenarios/realistic/complete_loss.yaml
seed: 2024
seeds: 20
set:
  duration_s: 25
grid:
  sensors.gyro.range_radps: [5, 7.5, 10, 12.5, 15, 17.5, 20, 25, 34.9]
