# 50% loss of effectiveness on rotor 1 (right arm) at t = 10 s, during the helix.
base: healthy.yaml
name: fault50
description: "Helix, 50% loss on rotor 1 at t = 10 s (Figs. 21-25)"
faults:
  - rotor: 1
    type: step
    loss: 0.5
    t_start_s: 10.0
