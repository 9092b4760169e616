trajectory:
  type: waypoints
  waypoints:
    - {position_m: [0, 0, -1], hold_s: 1}
    - {position_m: [1, 0, -1], hold_s: 1}
