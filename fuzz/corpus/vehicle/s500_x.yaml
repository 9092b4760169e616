# S500 quadrotor (the airframe of vehicles/s500.yaml: EMAX 2212/820KV motors, 10-inch propellers)
# flown as a quad X with PX4's motor numbering. Seen from above, nose up the page, body FRD
# (x forward, y right, z down):
#
#          3 (cw)           1 (ccw)
#              \    ^ x    /
#               \   |     /
#                 [ body ] ---> y
#               /         \
#              /           \
#          2 (ccw)          4 (cw)
#
# rotor 1 front-right (+a, +a), ccw    rotor 3 front-left (+a, -a), cw
# rotor 2 rear-left   (-a, -a), ccw    rotor 4 rear-right (-a, +a), cw
# a = l / sqrt(2), l = 0.243 m (centre to hub, as the "+" S500): a = 0.17182694782833102 m.
# Diagonal pairs spin alike (1, 2 ccw; 3, 4 cw), so yaw comes from the ccw pair against the cw pair.
# Hover: every rotor at sqrt(m g / (4 b)) = 4407.6 rpm (70.5% of 6250 rpm), as the "+" S500.
# Effectiveness matrix, ACAI per rotor loss: docs/vehicles.md. Every entry: value, unit, provenance.
name: s500_x
mass_kg:
  value: 1.6
  unit: kg
  provenance: "as vehicles/s500.yaml: chosen so that hover is near 4400 rpm (paper Sec. 4), sqrt(m g / 4 b) = 4408 rpm"
gravity_mps2:
  value: 9.81
  unit: m/s^2
  provenance: standard gravity
inertia_kgm2:
  value: [0.0176, 0.0176, 0.0362]
  unit: kg m^2
  provenance: "as vehicles/s500.yaml: measured 460 mm, 1.5 kg quadrotor (trifilar pendulum); the X layout moves the motors, not their distance, so Ixx = Iyy and Izz are kept"
thrust_coeff_N_per_rpm2:
  value: 2.019840e-7
  unit: N/rpm^2
  provenance: "as vehicles/s500.yaml: paper Sec. 2e, 7.89 N per motor at 6250 rpm, b = 7.89 / 6250^2"
torque_coeff_Nm_per_rpm2:
  value: 4.181069e-9
  unit: N m/rpm^2
  provenance: "as vehicles/s500.yaml: d = k b with k = 2.07e-2 m (paper Eq. 6)"
rotor_inertia_kgm2:
  value: 6.5e-5
  unit: kg m^2
  provenance: "as vehicles/s500.yaml: estimate, 10-inch propeller plus motor bell"
motor_bandwidth_radps:
  value: 30.0
  unit: rad/s
  provenance: "as vehicles/s500.yaml: estimate, typical 2212-class motor with a 10-inch propeller (Eq. 5 omega_0)"
motor_gain:
  value: 1.0
  unit: "1"
  provenance: "Eq. 5 gain K, command given in rpm"
rotor_speed_min_rpm:
  value: 0.0
  unit: rpm
  provenance: "as vehicles/s500.yaml: commands saturated to [0, 6250] rpm"
rotor_speed_max_rpm:
  value: 6250.0
  unit: rpm
  provenance: "paper Sec. 2e: Omega_max = 6250 rpm"
drag_translational_Nspm:
  value: [0.25, 0.25, 0.25]
  unit: N s/m
  provenance: "as vehicles/s500.yaml: estimate (kx, ky, kz)"
drag_rotational_Nms2:
  value: [1.0e-3, 1.0e-3, 1.0e-3]
  unit: N m s^2
  provenance: "as vehicles/s500.yaml: estimate (k_phi, k_theta, k_psi)"
rotor_reaction_torque:
  value: true
  unit: "1"
  provenance: "the yaw reaction +s_i J_T dOmega_i/dt of accelerating rotors is modelled (the paper's S500 leaves it out)"
rotors:
  value:
    - {position_m: [0.17182694782833102, 0.17182694782833102, 0.0], spin: ccw}
    - {position_m: [-0.17182694782833102, -0.17182694782833102, 0.0], spin: ccw}
    - {position_m: [0.17182694782833102, -0.17182694782833102, 0.0], spin: cw}
    - {position_m: [-0.17182694782833102, 0.17182694782833102, 0.0], spin: cw}
  unit: m
  provenance: "PX4 quad X numbering (1 front-right ccw, 2 rear-left ccw, 3 front-left cw, 4 rear-right cw); hubs at (+-l/sqrt2, +-l/sqrt2, 0) with l = 0.243 m, the S500's centre-to-hub distance (paper's Mx bound 1.917 N m = 7.89 N * l)"
