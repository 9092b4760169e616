base: healthy.yaml
faults:
  - {rotor: 2, loss: 0.3, t_start_s: 1}
vehicle: ../../vehicles/hexa_x.yaml
