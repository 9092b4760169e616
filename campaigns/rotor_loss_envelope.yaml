# The rotor-loss envelope (issue 9): the paper's controller (indi_mrac) against the fault-tolerant
# one (ftc_indi), each rotor 1-4 losing 0 to 100% of its effectiveness in 5% steps at t = 10 s of
# the 40 s helix, in calm air and in the paper's Dryden turbulence (W20 = 15 m/s), 20 turbulence
# and sensor-noise seeds each: 2 x 4 x 21 x 2 x 20 = 6720 flights.
#   rotorftc campaign campaigns/rotor_loss_envelope.yaml --out out/envelope --jobs 2
# The helix is raised to start at 10 m (as the issue flies the 90% and 100% cases): after a
# complete loss ftc_indi sinks 2-4 m while it spins up, which the paper's 2 m start has no room
# for; below 50% loss the altitude changes nothing for either controller.
name: rotor_loss_envelope
base: ../scenarios/paper/fault50.yaml
seed: 2026
seeds: 20
set:
  trajectory.helix.centre_m: [0, 0, -10]
  # Recovered = the 1 s RMS position error ends within 0.2 m (as campaigns/paper_sweep.yaml: the
  # paper's turbulence alone reaches 0.13 m on a healthy flight).
  metrics.recovery_band_m: 0.2
grid:
  controller.type: [indi_mrac, ftc_indi]
  faults.0.rotor: [1, 2, 3, 4]
  faults.0.loss: {from: 0.0, to: 1.0, step: 0.05}
  wind.dryden.enabled: [false, true]
