# ftc_indi through the complete loss of rotor 1 of vehicles/hexa_ppnnpn.yaml at 10 s, on the paper's
# helix in its Dryden turbulence (campaigns/hexa_losses_ppnnpn.yaml flies every rotor over 20
# seeds). What the controller sees: the true state with no delay, the IMU's noise.
base: ../paper/fault50.yaml
name: hexa_ppnnpn_complete_loss
vehicle: ../../vehicles/hexa_ppnnpn.yaml
controller:
  type: ftc_indi
faults:
  - rotor: 1
    type: step
    loss: 1.0
    t_start_s: 10.0
