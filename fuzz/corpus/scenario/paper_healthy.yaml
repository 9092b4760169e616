# The paper's Sec. 4 experiment, healthy vehicle. The paper gives no helix size, speed, duration
# or fault time; these are our choices (docs/scenarios.md, "The paper's experiments"):
# a 2 m radius helix flown at 0.5 rad/s (1 m/s) climbing 0.1 m/s from 2 m above ground, 40 s.
name: healthy
description: "Helix, no fault (paper Figs. 6-10)"
vehicle: ../../vehicles/s500.yaml
controller:
  type: indi_mrac   # the paper's controller (INDI + robust MRAC)
duration_s: 40
seed: 1
trajectory:
  type: helix
  helix:
    centre_m: [0, 0, -2]
    radius_m: 2.0
    angular_rate_radps: 0.5
    climb_rate_mps: 0.1
    ramp_s: 3.0
    yaw_mode: constant
    yaw_rad: 0.0
wind:
  dryden:
    w20_mps: 15      # the paper's low-altitude intensity; on in the turbulent variants
