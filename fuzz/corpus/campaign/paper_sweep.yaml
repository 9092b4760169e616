# The paper's fault sweep on rotor 1: loss of effectiveness 0 to 0.70 in steps of 0.01 at t = 10 s
# of the 40 s helix, in calm air and in Dryden turbulence, 20 seeds each: 71 x 2 x 20 = 2840 flights.
#   rotorftc campaign campaigns/paper_sweep.yaml --out out/paper_sweep --jobs 2
name: paper_sweep
base: ../scenarios/paper/fault50.yaml
seed: 2024
seeds: 20
set:
  # Recovered = the 1 s RMS position error ends within 0.2 m. The default band (0.1 m) is tight
  # for the paper's strong turbulence (sigma_u = 2.9 m/s), where a healthy flight's error already
  # reaches 0.13 m: at 0.1 m the envelope would measure the turbulence, not the fault.
  metrics.recovery_band_m: 0.2
grid:
  faults.0.loss: {from: 0.0, to: 0.70, step: 0.01}
  wind.dryden.enabled: [false, true]
