# Two opposing rotors (1 and 2, both counter-clockwise) lost at once while hovering at 10 m, the
# S500 lightened to 1.2 kg so that rotors 3 and 4 alone can carry it (2 b Omega_max^2 = 15.8 N
# against 11.8 N of weight). No single rotor explains the residual (pure thrust and yaw): the
# pair hypothesis isolates both; the vehicle spins on rotors 3 and 4 (docs/ftc.md).
base: ../paper/healthy.yaml
name: ftc_two_opposing
description: "Hover at 10 m, 1.2 kg, rotors 1 and 2 lost at t = 5 s, ftc_indi"
controller:
  type: ftc_indi
vehicle_overrides:
  mass_kg: 1.2
duration_s: 30
trajectory:
  type: hover
  hover:
    position_m: [0, 0, -10]
faults:
  - rotor: 1
    type: step
    loss: 1.0
    t_start_s: 5.0
  - rotor: 2
    type: step
    loss: 1.0
    t_start_s: 5.0
