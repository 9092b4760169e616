# Hexarotor X, spin arrangement PPNNPN (Schneider et al.; P = ccw seen from above, N = cw), the
# same frame and propulsion as vehicles/hexa_x.yaml; body FRD (x forward, y right, z down), seen
# from above with the nose up the page:
#
#                6 (cw)    1 (ccw)
#                    \   ^ x   /
#                     \  |    /
#        5 (ccw) ----- [ body ] ----- 2 (ccw)  ---> y
#                     /       \
#                    /         \
#                4 (cw)    3 (cw)
#
# rotor i sits at azimuth 30 + 60 (i - 1) degrees, measured from the nose towards the right wing
# (clockwise seen from above): 1 front-right (30), 2 right (90), 3 rear-right (150),
# 4 rear-left (210), 5 left (270), 6 front-left (330); hubs at R = 0.275 m, in the plane z = 0.
# Spins: 1 ccw, 2 ccw, 3 cw, 4 cw, 5 ccw, 6 cw (the string P P N N P N indexed by rotor number).
# Losing rotor 1, 2, 3 or 4 leaves it controllable at hover with yaw (ACAI > 0); losing rotor 5
# or 6 (the two rotors whose neighbours both spin the other way) does not (ACAI < 0 here, and
# never > 0 whatever the thrust margin). docs/vehicles.md has the numbers and the derivation.
#
# Frame and propulsion (assumptions, stated because no manufacturer sheet could be consulted here):
# a 550 mm class hexarotor (DJI Flame Wheel F550 class: 550 mm motor-to-motor diagonal, so hubs
# at R = 0.275 m from the centre), 2312-class ~960 KV motors on 4S with 9.4 x 5 inch propellers,
# 2.0 kg all-up. Mass model for the inertia (principal axes, the arms in the x-y plane):
#   6 motor + propeller units at the hubs, 0.080 kg each, r = 0.275 m      -> sum m r^2 = 0.036300
#   6 arms, 0.060 kg each, uniform rods from r1 = 0.045 m to R = 0.275 m
#     (m (R^3 - r1^3) / (3 (R - r1)) each)                                -> 0.010803
#   6 ESCs, 0.025 kg each, r = 0.15 m                                      -> 0.003375
#   in-plane total J_p = 0.050478 kg m^2; six arms 60 degrees apart give sum cos^2 = sum sin^2 = 3,
#   so they add J_p / 2 to Ixx and to Iyy and J_p to Izz;
#   centre body 2.0 - 6 (0.080 + 0.060 + 0.025) = 1.010 kg (battery 4S 5000 mAh about 0.55 kg,
#   plates, flight controller, GPS, receiver, wiring) as a uniform box 0.16 x 0.16 x 0.08 m:
#   Ixx = Iyy = 1.010 (0.16^2 + 0.08^2) / 12 = 0.002693, Izz = 1.010 (0.16^2 + 0.16^2) / 12 = 0.004309.
#   Ixx = Iyy = 0.025239 + 0.002693 = 0.027932 -> 0.0279; Izz = 0.050478 + 0.004309 = 0.054787
#   -> 0.0548 (Izz <= Ixx + Iyy = 0.0558 holds: the body has thickness).
# Rotor limits: 8.0 N (815 g) per motor at 8000 rpm (full throttle, loaded; no-load 960 KV x
# 14.8 V = 14200 rpm); b = 8.0 / 8000^2 = 1.25e-7 N/rpm^2. Check against propeller theory:
# C_T = T / (rho n^2 D^4) = 8.0 / (1.225 (8000/60)^2 0.23876^4) = 0.113, typical of such propellers.
# Hover: all rotors at sqrt(m g / (6 b)) = sqrt(19.62 / 7.5e-7) = 5114.7 rpm = 63.9% of 8000 rpm.
# Effectiveness matrix, hover and ACAI per rotor loss: docs/vehicles.md.
name: hexa_ppnnpn
mass_kg:
  value: 2.0
  unit: kg
  provenance: "assumption: all-up mass of a 550 mm class hexarotor with a 4S 5000 mAh battery and no payload (the class flies at roughly 1.2-2.4 kg); breakdown in the header"
gravity_mps2:
  value: 9.81
  unit: m/s^2
  provenance: standard gravity
inertia_kgm2:
  value: [0.0279, 0.0279, 0.0548]
  unit: kg m^2
  provenance: "point-mass and rod model in the header: hubs 6 x 0.080 kg at 0.275 m, arms 6 x 0.060 kg rods 0.045-0.275 m, ESCs 6 x 0.025 kg at 0.15 m, 1.010 kg centre box 0.16 x 0.16 x 0.08 m; computed 0.027932, 0.027932, 0.054787"
thrust_coeff_N_per_rpm2:
  value: 1.25e-7
  unit: N/rpm^2
  provenance: "b = T_max / Omega_max^2 = 8.0 N / 8000^2 rpm^2 (assumed 815 g static thrust of a 2312-class motor with a 9.4 x 5 inch propeller on 4S; C_T = 0.113)"
torque_coeff_Nm_per_rpm2:
  value: 2.125e-9
  unit: N m/rpm^2
  provenance: "d = k b with k = C_Q D / C_T = (C_P / 2 pi) D / C_T = (0.05 / 2 pi) 0.23876 m / 0.113 = 0.0168 m, taken as 0.017 m (assumed static power coefficient C_P = 0.05)"
rotor_inertia_kgm2:
  value: 6.6e-5
  unit: kg m^2
  provenance: "13 g propeller as a rod of length D = 0.23876 m: m D^2 / 12 = 6.18e-5, plus a 25 g motor bell as a ring of radius 13.5 mm: 4.6e-6"
motor_bandwidth_radps:
  value: 30.0
  unit: rad/s
  provenance: "estimate, as the S500's 2212-class motor with a 10-inch propeller (no data for this motor and propeller)"
motor_gain:
  value: 1.0
  unit: "1"
  provenance: "command given in rpm"
rotor_speed_min_rpm:
  value: 0.0
  unit: rpm
  provenance: "commands saturated to [0, Omega_max], as the S500"
rotor_speed_max_rpm:
  value: 8000.0
  unit: rpm
  provenance: "assumption: loaded full-throttle speed of a ~960 KV motor on 4S with a 9.4-inch propeller (no-load 14200 rpm)"
drag_translational_Nspm:
  value: [0.30, 0.30, 0.30]
  unit: N s/m
  provenance: "estimate: the S500's 0.25 scaled by 1.2 for the larger frame (kx, ky, kz)"
drag_rotational_Nms2:
  value: [1.5e-3, 1.5e-3, 1.5e-3]
  unit: N m s^2
  provenance: "estimate: the S500's 1e-3 scaled by 1.5 for six rotors on longer arms (k_phi, k_theta, k_psi)"
rotor_reaction_torque:
  value: true
  unit: "1"
  provenance: "the yaw reaction +s_i J_T dOmega_i/dt of accelerating rotors is modelled"
rotors:
  value:
    - {position_m: [0.23815698604072064, 0.1375, 0.0], spin: ccw}
    - {position_m: [0.0, 0.275, 0.0], spin: ccw}
    - {position_m: [-0.23815698604072064, 0.1375, 0.0], spin: cw}
    - {position_m: [-0.23815698604072064, -0.1375, 0.0], spin: cw}
    - {position_m: [0.0, -0.275, 0.0], spin: ccw}
    - {position_m: [0.23815698604072064, -0.1375, 0.0], spin: cw}
  unit: m
  provenance: "550 mm motor-to-motor diagonal: hubs at R = 0.275 m; rotor i at azimuth 30 + 60 (i - 1) degrees from the nose towards the right (x = R cos, y = R sin; R sqrt(3)/2 = 0.23815698604072064 m, R/2 = 0.1375 m); spins PPNNPN: 1 ccw, 2 ccw, 3 cw, 4 cw, 5 ccw, 6 cw"
