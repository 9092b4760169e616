# Every controller against the loss of rotor 1 (issue 10): 0, 20, 40, 50, 60, 80 and 100% at
# t = 10 s of the 40 s helix, calm air and the paper's Dryden turbulence, 20 turbulence and
# sensor-noise seeds each: 5 controllers x 7 losses x 2 winds x 20 seeds = 1400 flights.
#   rotorftc campaign campaigns/controllers.yaml --out out/controllers --jobs 2
# runs.csv has a controller.type column; the model-error sweep is campaigns/controllers_model_error.yaml.
name: controllers
base: ../scenarios/paper/fault50.yaml
seed: 2026
seeds: 20
set:
  metrics.recovery_band_m: 0.2   # as paper_sweep.yaml: the paper's turbulence alone reaches 0.13 m
grid:
  controller.type: [indi_mrac, indi, ftc_indi, pid, ndi]
  faults.0.loss: [0.0, 0.2, 0.4, 0.5, 0.6, 0.8, 1.0]
  wind.dryden.enabled: [false, true]
