// The one place where the log's frames become three.js's.
//
// Log: world NED (x north, y east, z down), body FRD (x forward, y right, z down).
// three.js: y up. We map a NED vector (n, e, d) to three (X, Y, Z) = (e, -d, -n):
// X = east, Y = up, Z = south. Both frames are right-handed and the map is a proper rotation
// M, so a rotation R_NED becomes M R M^T, i.e. the quaternion keeps w and maps its vector part
// like any vector. Body FRD vectors use the same map for the vehicle's local frame
// (X = right, Y = up (-z_B), Z = back (-x_B)).

export function nedToThree(n, e, d) {
  return [e, -d, -n];
}

/// Quaternion q_WB (w, x, y, z) in NED/FRD -> three.js [x, y, z, w] (for Quaternion.set).
export function quatNedToThree(w, x, y, z) {
  const v = nedToThree(x, y, z);
  return [v[0], v[1], v[2], w];
}

/// q from ZYX Euler angles (R = Rz(psi) Ry(theta) Rx(phi)), as (w, x, y, z).
export function quatFromEuler(phi, theta, psi) {
  const cr = Math.cos(phi / 2), sr = Math.sin(phi / 2);
  const cp = Math.cos(theta / 2), sp = Math.sin(theta / 2);
  const cy = Math.cos(psi / 2), sy = Math.sin(psi / 2);
  return [
    cy * cp * cr + sy * sp * sr,
    cy * cp * sr - sy * sp * cr,
    cy * sp * cr + sy * cp * sr,
    sy * cp * cr - cy * sp * sr,
  ];
}
