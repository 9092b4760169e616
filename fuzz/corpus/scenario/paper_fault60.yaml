# 60% loss of effectiveness on rotor 1 (right arm) at t = 10 s, during the helix.
base: healthy.yaml
name: fault60
description: "Helix, 60% loss on rotor 1 at t = 10 s (beyond the paper: the faulty rotor saturates)"
faults:
  - rotor: 1
    type: step
    loss: 0.6
    t_start_s: 10.0
