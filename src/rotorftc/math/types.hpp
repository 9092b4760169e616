#pragma once
// Fixed-size linear-algebra types used throughout rotorftc (no heap allocation).
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace rotorftc {

using Vec3 = Eigen::Matrix<double, 3, 1>;
using Vec4 = Eigen::Matrix<double, 4, 1>;
using Mat3 = Eigen::Matrix<double, 3, 3>;
using Mat4 = Eigen::Matrix<double, 4, 4>;
using Quat = Eigen::Quaternion<double>;

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kRpmToRadps = 2.0 * kPi / 60.0;  // rpm -> rad/s
inline constexpr double kFtToM = 0.3048;

}  // namespace rotorftc
