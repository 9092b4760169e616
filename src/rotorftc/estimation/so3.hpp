#pragma once
// Rotation vectors and quaternions for the estimators: the exponential and logarithm maps and
// the cross-product matrix.
#include <cmath>

#include "rotorftc/math/types.hpp"

namespace rotorftc::estimation {

/// [v]x: skew(v) * u = v x u.
inline Mat3 skew(const Vec3& v) {
  Mat3 m;
  m << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return m;
}

/// The unit quaternion of the rotation by |phi| about phi / |phi|.
inline Quat quat_exp(const Vec3& phi) {
  const double a = phi.norm();
  if (a < 1e-8) {
    const Quat q(1.0, 0.5 * phi.x(), 0.5 * phi.y(), 0.5 * phi.z());
    return q.normalized();
  }
  const double s = std::sin(0.5 * a) / a;
  return Quat(std::cos(0.5 * a), s * phi.x(), s * phi.y(), s * phi.z());
}

/// The rotation vector of a unit quaternion (angle in [0, pi]).
inline Vec3 quat_log(const Quat& q_in) {
  const Quat q = q_in.w() < 0.0 ? Quat(-q_in.w(), -q_in.x(), -q_in.y(), -q_in.z()) : q_in;
  const Vec3 v(q.x(), q.y(), q.z());
  const double s = v.norm();
  if (s < 1e-12) return 2.0 * v;
  return 2.0 * std::atan2(s, q.w()) / s * v;
}

}  // namespace rotorftc::estimation
