#pragma once
// Rotations: ZYX Euler angles (yaw psi, pitch theta, roll phi), R_WB = Rz(psi) Ry(theta) Rx(phi),
// unit quaternions q_WB mapping body (FRD) vectors into the world (NED) frame.
#include <cmath>

#include "rotorftc/math/types.hpp"

namespace rotorftc::math {

/// Euler angles [phi, theta, psi] (rad) -> unit quaternion q_WB.
inline Quat quat_from_euler(const Vec3& euler_rad) {
  const double hr = 0.5 * euler_rad.x(), hp = 0.5 * euler_rad.y(), hy = 0.5 * euler_rad.z();
  const double cr = std::cos(hr), sr = std::sin(hr);
  const double cp = std::cos(hp), sp = std::sin(hp);
  const double cy = std::cos(hy), sy = std::sin(hy);
  return Quat(cy * cp * cr + sy * sp * sr,   // w
              cy * cp * sr - sy * sp * cr,   // x
              cy * sp * cr + sy * cp * sr,   // y
              sy * cp * cr - cy * sp * sr);  // z
}

/// Unit quaternion q_WB -> Euler angles [phi, theta, psi] (rad), psi and phi in (-pi, pi].
inline Vec3 euler_from_quat(const Quat& q) {
  const double w = q.w(), x = q.x(), y = q.y(), z = q.z();
  const double phi = std::atan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y));
  double s = 2.0 * (w * y - z * x);
  s = s > 1.0 ? 1.0 : (s < -1.0 ? -1.0 : s);
  const double theta = std::asin(s);
  const double psi = std::atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z));
  return {phi, theta, psi};
}

/// R_WB from Euler angles [phi, theta, psi], written out as in Eq. 1 of the paper.
inline Mat3 rotation_from_euler(const Vec3& euler_rad) {
  const double cf = std::cos(euler_rad.x()), sf = std::sin(euler_rad.x());
  const double ct = std::cos(euler_rad.y()), st = std::sin(euler_rad.y());
  const double cp = std::cos(euler_rad.z()), sp = std::sin(euler_rad.z());
  Mat3 R;
  R << cp * ct, cp * st * sf - sp * cf, cp * st * cf + sp * sf,  //
      sp * ct, sp * st * sf + cp * cf, sp * st * cf - cp * sf,   //
      -st, ct * sf, ct * cf;
  return R;
}

/// Euler-angle rates from body rates (Eq. 3). Singular at theta = +-pi/2.
inline Vec3 euler_rates_from_body_rates(const Vec3& euler_rad, const Vec3& omega_B) {
  const double cf = std::cos(euler_rad.x()), sf = std::sin(euler_rad.x());
  const double ct = std::cos(euler_rad.y()), tt = std::tan(euler_rad.y());
  const double p = omega_B.x(), q = omega_B.y(), r = omega_B.z();
  return {p + q * sf * tt + r * cf * tt, q * cf - r * sf, (q * sf + r * cf) / ct};
}

/// Body rates from Euler-angle rates (inverse of Eq. 3).
inline Vec3 body_rates_from_euler_rates(const Vec3& euler_rad, const Vec3& euler_rates) {
  const double cf = std::cos(euler_rad.x()), sf = std::sin(euler_rad.x());
  const double ct = std::cos(euler_rad.y()), st = std::sin(euler_rad.y());
  const double fd = euler_rates.x(), td = euler_rates.y(), pd = euler_rates.z();
  return {fd - st * pd, cf * td + sf * ct * pd, -sf * td + cf * ct * pd};
}

/// Wrap an angle to (-pi, pi].
inline double wrap_pi(double a) {
  a = std::remainder(a, 2.0 * kPi);
  return a <= -kPi ? a + 2.0 * kPi : a;
}

}  // namespace rotorftc::math
