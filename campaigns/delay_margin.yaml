# The delay margin (docs/sensing.md): ftc_indi and indi through a 50% and a complete loss of
# rotor 1 on the realistic preset, the actuator delay swept from 0 to 40 ms on top of the
# preset's 2 ms IMU delay (the total latency is their sum), ftc_indi with the latencies known
# (controller.ftc.latency.from_scenario, the preset's setting) and unknown; indi has no latency
# keys, so its two halves are the same flights. 20 seeds, 25 s flights:
# 2 controllers x 2 losses x 2 x 14 delays x 20 seeds = 2240 flights (about 6 min on 2 cores).
#   rotorftc campaign campaigns/delay_margin.yaml --out out/delay_margin --jobs 2
# The margin is the largest total latency at which every seed completes.
name: delay_margin
base: ../scenarios/realistic/fault50.yaml
seed: 2023
seeds: 20
set:
  duration_s: 25
  # "Known" here means told exactly: the preset's declared 2 ms of gyro-delay range is switched
  # off, so that "unknown" (from_scenario false) predicts nothing (docs/sensing.md).
  controller.ftc.latency.gyro_uncertainty_s: 0
grid:
  controller.type: [ftc_indi, indi]
  faults.0.loss: [0.5, 1.0]
  controller.ftc.latency.from_scenario: [true, false]
  actuator.delay_s: [0, 0.002, 0.004, 0.006, 0.008, 0.010, 0.012, 0.014, 0.016, 0.018, 0.020, 0.025, 0.030, 0.040]
