#pragma once
// Rotor speeds <-> thrust and body moments for the "+" layout (Eq. 7-10).
// Rotor 1 right (+y), 2 left (-y), 3 front (+x), 4 rear (-x); 1, 2 spin counter-clockwise seen
// from above (yaw reaction +d Omega^2), 3, 4 clockwise (-d Omega^2).
#include <algorithm>
#include <cmath>

#include "rotorftc/model/vehicle_params.hpp"

namespace rotorftc::model {

/// U = [T (N), Mx, My, Mz (N m)] in the body frame FRD; T acts along -z_B.
using Wrench = Vec4;

class Mixer {
 public:
  explicit Mixer(const VehicleParams& p) {
    const double b = p.thrust_coeff_N_per_rpm2, d = p.torque_coeff_Nm_per_rpm2;
    const double bl = b * p.arm_length_m;
    // Eq. 7, K_Omega2U
    K_ << b, b, b, b,  //
        -bl, bl, 0, 0,  //
        0, 0, bl, -bl,  //
        d, d, -d, -d;
    K_inv_ = K_.inverse();  // Eq. 8, K_U2Omega (closed form exists; the 4x4 inverse is exact here)
    speed_min_rpm_ = p.rotor_speed_min_rpm;
    speed_max_rpm_ = p.rotor_speed_max_rpm;
    const double w2 = speed_max_rpm_ * speed_max_rpm_;
    thrust_max_N_ = 4.0 * b * w2;    // Eq. 9
    mxy_max_Nm_ = bl * w2;           // Eq. 10
    mz_max_Nm_ = d * (w2 + w2);      // Eq. 10
  }

  /// Eq. 7: wrench of rotors spinning at `speed_rpm` with effectiveness e_i = 1 - f_i.
  Wrench wrench(const Vec4& speed_rpm, const Vec4& effectiveness = Vec4::Ones()) const {
    return K_ * speed_rpm.cwiseProduct(speed_rpm).cwiseProduct(effectiveness);
  }

  /// Eq. 8: squared speeds (rpm^2) that produce U exactly; entries may be negative.
  Vec4 speed_squared(const Wrench& U) const { return K_inv_ * U; }

  /// Eq. 8 followed by the speed limits: each Omega_i^2 clamped to [min^2, max^2], then sqrt.
  Vec4 speed_command(const Wrench& U) const {
    const Vec4 w2 = speed_squared(U);
    Vec4 out;
    const double lo = speed_min_rpm_ * speed_min_rpm_, hi = speed_max_rpm_ * speed_max_rpm_;
    for (int i = 0; i < kNumRotors; ++i) out[i] = std::sqrt(std::clamp(w2[i], lo, hi));
    return out;
  }

  /// Saturate a rotor command to [min, max] rpm.
  Vec4 saturate(const Vec4& speed_rpm) const {
    return speed_rpm.cwiseMax(speed_min_rpm_).cwiseMin(speed_max_rpm_);
  }

  const Mat4& K() const { return K_; }
  const Mat4& K_inv() const { return K_inv_; }
  double thrust_max_N() const { return thrust_max_N_; }
  double moment_xy_max_Nm() const { return mxy_max_Nm_; }
  double moment_z_max_Nm() const { return mz_max_Nm_; }
  double speed_min_rpm() const { return speed_min_rpm_; }
  double speed_max_rpm() const { return speed_max_rpm_; }

 private:
  Mat4 K_, K_inv_;
  double speed_min_rpm_ = 0, speed_max_rpm_ = 0;
  double thrust_max_N_ = 0, mxy_max_Nm_ = 0, mz_max_Nm_ = 0;
};

}  // namespace rotorftc::model
