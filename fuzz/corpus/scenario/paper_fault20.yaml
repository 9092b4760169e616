# 20% loss of effectiveness on rotor 1 (right arm) at t = 10 s, during the helix.
base: healthy.yaml
name: fault20
description: "Helix, 20% loss on rotor 1 at t = 10 s (Figs. 11-15)"
faults:
  - rotor: 1
    type: step
    loss: 0.2
    t_start_s: 10.0
