# 40% loss of effectiveness on rotor 1 (right arm) at t = 10 s, during the helix.
base: healthy.yaml
name: fault40
description: "Helix, 40% loss on rotor 1 at t = 10 s (Figs. 16-20)"
faults:
  - rotor: 1
    type: step
    loss: 0.4
    t_start_s: 10.0
