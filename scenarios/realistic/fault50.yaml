# The realistic preset (healthy.yaml) with a 50% loss of rotor 1 at t = 10 s, flown by ftc_indi.
base: healthy.yaml
name: realistic_fault50
description: "Realistic preset, 50% loss on rotor 1 at t = 10 s, ftc_indi"
controller:
  type: ftc_indi
faults:
  - rotor: 1
    type: step
    loss: 0.5
    t_start_s: 10.0
