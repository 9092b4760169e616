# Every controller under model error it does not know about (issue 10, docs/baselines.md): the
# controller's inertia and motor bandwidth x0.5 to x2 and the gyro 0 to 3 control steps late,
# all combinations, on the helix with a 40% loss of rotor 1 at t = 10 s, calm air, 2 sensor-noise
# seeds: 5 controllers x 5 x 5 x 4 x 2 = 1000 flights.
#   rotorftc campaign campaigns/controllers_model_error.yaml --out out/model_error --jobs 2
name: controllers_model_error
base: ../scenarios/paper/fault40.yaml
seed: 2027
seeds: 2
set:
  metrics.recovery_band_m: 0.2
grid:
  controller.type: [indi_mrac, indi, ftc_indi, pid, ndi]
  model_error.inertia_scale: [0.5, 0.75, 1.0, 1.5, 2.0]
  model_error.motor_bandwidth_scale: [0.5, 0.75, 1.0, 1.5, 2.0]
  model_error.gyro_delay_steps: [0, 1, 2, 3]
