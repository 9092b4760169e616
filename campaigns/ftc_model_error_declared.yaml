# ftc_indi on the model-error grid of controllers_model_error.yaml (inertia and motor bandwidth
# x0.5 to x2, the gyro 0 to 3 control steps late, 40% loss of rotor 1 at t = 10 s, calm air, 20
# sensor-noise seeds), with the model uncertainty declared to cover the grid's inertia range
# (controller.ftc.uncertainty: inertia 1.0, mass and b 0.1), without and with the moment
# adaptation (controller.ftc.fdi.adapt_moment): 2 x 5 x 5 x 4 x 20 = 4000 flights, docs/ftc.md 6a.
# The controller reads the true state; the gyro delay is the only latency, and it is unknown to it.
#   rotorftc campaign campaigns/ftc_model_error_declared.yaml --out out/ftc_me --jobs 2
name: ftc_model_error_declared
base: ../scenarios/paper/fault40.yaml
seed: 2027
seeds: 20
set:
  metrics.recovery_band_m: 0.2
  controller.type: ftc_indi
  controller.ftc.uncertainty.inertia: 1.0
  controller.ftc.uncertainty.mass: 0.1
  controller.ftc.uncertainty.thrust_coefficient: 0.1
grid:
  controller.ftc.fdi.adapt_moment: [false, true]
  model_error.inertia_scale: [0.5, 0.75, 1.0, 1.5, 2.0]
  model_error.motor_bandwidth_scale: [0.5, 0.75, 1.0, 1.5, 2.0]
  model_error.gyro_delay_steps: [0, 1, 2, 3]
