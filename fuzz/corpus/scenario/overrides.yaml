vehicle_overrides:
  mass_kg: 1.2
  rotors:
    - {position_m: [0.2, 0.2, 0], spin: ccw}
    - {position_m: [-0.2, 0.2, 0], spin: cw}
    - {position_m: [-0.2, -0.2, 0], spin: ccw}
    - {position_m: [0.2, -0.2, 0], spin: cw}
