# The realistic preset (healthy.yaml) with a complete loss of rotor 1 at t = 10 s, flown by
# ftc_indi (the spinning hover of docs/ftc.md).
base: healthy.yaml
name: realistic_complete_loss
description: "Realistic preset, rotor 1 lost at t = 10 s, ftc_indi"
controller:
  type: ftc_indi
faults:
  - rotor: 1
    type: step
    loss: 1.0
    t_start_s: 10.0
