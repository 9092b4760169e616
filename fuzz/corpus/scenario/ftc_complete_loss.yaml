# Complete loss of rotor 1 at t = 10 s during the paper's helix, flown by the fault-tolerant
# controller (docs/ftc.md). The helix is raised to 10 m: after the loss the vehicle sinks about
# 2.5-3 m while it spins up, which the paper's 2 m start altitude has no room for.
base: ../paper/fault50.yaml
name: ftc_complete_loss
description: "Helix at 10 m, rotor 1 lost at t = 10 s, ftc_indi (spinning hover)"
controller:
  type: ftc_indi
trajectory:
  helix:
    centre_m: [0, 0, -10]
faults:
  - rotor: 1
    type: step
    loss: 1.0
    t_start_s: 10.0
