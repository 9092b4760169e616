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

/// Most rotors an airframe may have. Per-rotor vectors have this fixed capacity and a run-time
/// size (the airframe's rotor count), so nothing per step touches the heap.
inline constexpr int kMaxRotors = 8;
/// One value per rotor (speeds, commands, effectiveness): size n_rotors, capacity kMaxRotors.
using RotorVector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxRotors, 1>;
/// Wrench [T (N), Mx, My, Mz (N m)] in the body frame FRD, T along -z_B. Not a rotor vector.
using Wrench = Eigen::Matrix<double, 4, 1>;
/// Effectiveness matrix: column i is the wrench of rotor i per unit of Omega_i^2 (rpm^2).
using EffectivenessMatrix =
    Eigen::Matrix<double, 4, Eigen::Dynamic, Eigen::ColMajor, 4, kMaxRotors>;

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kRpmToRadps = 2.0 * kPi / 60.0;  // rpm -> rad/s
inline constexpr double kFtToM = 0.3048;

}  // namespace rotorftc
