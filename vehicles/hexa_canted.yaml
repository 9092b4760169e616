# Hexarotor X with canted rotors (after Giribet, Sanchez-Pena and Ghersin, "Analysis and design of
# a tilted rotor hexacopter for fault tolerance", IEEE Trans. Aerospace and Electronic Systems
# 52(4), 2016): the frame, propulsion, mass and spins of vehicles/hexa_x.yaml (PNPNPN, rotor i at
# azimuth 30 + 60 (i - 1) degrees from the nose towards the right wing, hubs at R = 0.275 m in the
# plane z = 0; the derivations of every value are in that file's header), with each rotor tilted
# about its own arm by alpha_i = +15 degrees on the ccw rotors (1, 3, 5) and -15 degrees on the cw
# rotors (2, 4, 6): alternately +/-15 degrees around the ring.
#
# Tilt about the arm (unit vector u_i = (cos az_i, sin az_i, 0) outwards), right-handed: the thrust
# axis -z_B turns towards the tangent t_i = (-sin az_i, cos az_i, 0) (the direction of increasing
# azimuth, clockwise seen from above):
#   a_i = sin(alpha_i) t_i - cos(alpha_i) z_B
#       = (-sin alpha_i sin az_i, sin alpha_i cos az_i, -cos alpha_i)
# sin 15 deg = 0.25881904510252074, cos 15 deg = 0.9659258262890683; sin 15 sin 30 = 0.12940952255126037,
# sin 15 cos 30 = 0.22414386804201336.
#
# What the tilt does (docs/vehicles.md works it out): thrust b cos15 Omega^2 along -z_B per rotor,
# a tangential force b sin(alpha_i) Omega^2 t_i, and a yaw moment s_i (R b sin15 + d cos15) Omega^2
# (the tangential force at the arm adds to the drag torque: the sign of alpha_i is chosen so; an
# assumption, the paper's figures could not be consulted here), 5.2 times the untilted d Omega^2.
# Healthy hover: every rotor at sqrt(m g / (6 b cos15)) = 5204.1 rpm; the tangential forces of
# the ccw and of the cw rotors each sum to zero (three vectors 120 degrees apart).
name: hexa_canted
mass_kg:
  value: 2.0
  unit: kg
  provenance: "assumption: all-up mass of a 550 mm class hexarotor with a 4S 5000 mAh battery and no payload (the class flies at roughly 1.2-2.4 kg); breakdown in the header of vehicles/hexa_x.yaml"
gravity_mps2:
  value: 9.81
  unit: m/s^2
  provenance: standard gravity
inertia_kgm2:
  value: [0.0279, 0.0279, 0.0548]
  unit: kg m^2
  provenance: "point-mass and rod model in the header of vehicles/hexa_x.yaml (the tilt moves no mass that matters): hubs 6 x 0.080 kg at 0.275 m, arms 6 x 0.060 kg rods 0.045-0.275 m, ESCs 6 x 0.025 kg at 0.15 m, 1.010 kg centre box 0.16 x 0.16 x 0.08 m; computed 0.027932, 0.027932, 0.054787"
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
  provenance: "the reaction -s_i J_T dOmega_i/dt a_i of accelerating rotors (along each rotor's axis) is modelled"
rotors:
  value:
    - {position_m: [0.23815698604072064, 0.1375, 0.0], axis: [-0.12940952255126037, 0.22414386804201336, -0.9659258262890683], spin: ccw}
    - {position_m: [0.0, 0.275, 0.0], axis: [0.25881904510252074, 0.0, -0.9659258262890683], spin: cw}
    - {position_m: [-0.23815698604072064, 0.1375, 0.0], axis: [-0.12940952255126037, -0.22414386804201336, -0.9659258262890683], spin: ccw}
    - {position_m: [-0.23815698604072064, -0.1375, 0.0], axis: [-0.12940952255126037, 0.22414386804201336, -0.9659258262890683], spin: cw}
    - {position_m: [0.0, -0.275, 0.0], axis: [0.25881904510252074, 0.0, -0.9659258262890683], spin: ccw}
    - {position_m: [0.23815698604072064, -0.1375, 0.0], axis: [-0.12940952255126037, -0.22414386804201336, -0.9659258262890683], spin: cw}
  unit: m
  provenance: "hubs as vehicles/hexa_x.yaml (550 mm motor-to-motor diagonal, R = 0.275 m, azimuth 30 + 60 (i - 1) degrees, PNPNPN); axes: each rotor tilted about its arm by +15 degrees (ccw rotors 1, 3, 5) or -15 degrees (cw rotors 2, 4, 6), after Giribet et al. 2016, a_i = (-sin alpha_i sin az_i, sin alpha_i cos az_i, -cos alpha_i) (header)"
