# S500 quadrotor with EMAX 2212/820KV motors, "+" layout (rotor 1 right, 2 left, 3 front, 4 rear),
# the paper's vehicle. The paper's Table 1 is lost; the values are reconstructed from the numbers
# the paper does give, or sourced estimates (docs/model.md, "Parameters").
# Each entry: value, unit (checked by the loader) and provenance. Healthy hover: 4408 rpm.
name: s500
mass_kg:
  value: 1.6
  unit: kg
  provenance: "chosen so that hover is near 4400 rpm (paper Sec. 4): sqrt(m g / 4 b) = 4408 rpm"
gravity_mps2:
  value: 9.81
  unit: m/s^2
  provenance: standard gravity
inertia_kgm2:
  value: [0.0176, 0.0176, 0.0362]
  unit: kg m^2
  provenance: "measured 460 mm, 1.5 kg quadrotor (trifilar pendulum); Izz exceeds Ixx + Iyy by 3%, kept (docs/model.md)"
rotors:
  value:
    - {position_m: [0.0, 0.243, 0.0], spin: ccw}   # 1: right arm
    - {position_m: [0.0, -0.243, 0.0], spin: ccw}  # 2: left arm
    - {position_m: [0.243, 0.0, 0.0], spin: cw}    # 3: front arm
    - {position_m: [-0.243, 0.0, 0.0], spin: cw}   # 4: rear arm
  unit: m
  provenance: "the paper's mixer (Eq. 7): '+' layout, 1 and 2 counter-clockwise; arm l = 0.243 m from the paper's Mx bound 1.917 N m = b l Omega_max^2 = 7.89 N * l"
thrust_coeff_N_per_rpm2:
  value: 2.019840e-7
  unit: N/rpm^2
  provenance: "paper Sec. 2e: 7.89 N per motor at 6250 rpm, b = 7.89 / 6250^2"
torque_coeff_Nm_per_rpm2:
  value: 4.181069e-9
  unit: N m/rpm^2
  provenance: "d = k b with k = 2.07e-2 m (paper Eq. 6)"
rotor_inertia_kgm2:
  value: 6.5e-5
  unit: kg m^2
  provenance: "estimate: 10-inch propeller plus motor bell"
motor_bandwidth_radps:
  value: 30.0
  unit: rad/s
  provenance: "estimate: typical 2212-class motor with a 10-inch propeller (Eq. 5 omega_0)"
motor_gain:
  value: 1.0
  unit: "1"
  provenance: "Eq. 5 gain K, command given in rpm"
rotor_speed_min_rpm:
  value: 0.0
  unit: rpm
  provenance: "commands saturated to [0, 6250] rpm (paper Sec. 2e)"
rotor_speed_max_rpm:
  value: 6250.0
  unit: rpm
  provenance: "paper Sec. 2e: Omega_max = 6250 rpm"
drag_translational_Nspm:
  value: [0.25, 0.25, 0.25]
  unit: N s/m
  provenance: "estimate (kx, ky, kz)"
drag_rotational_Nms2:
  value: [1.0e-3, 1.0e-3, 1.0e-3]
  unit: N m s^2
  provenance: "estimate (k_phi, k_theta, k_psi)"
rotor_reaction_torque:
  value: false
  unit: "1"
  provenance: "the paper omits the spin-up reaction torque; off so that the paper's experiments stay the paper's"
