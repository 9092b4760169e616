#pragma once
// Rotor geometry -> effectiveness -> wrench. Built once from VehicleParams; per-rotor values live
// in fixed-capacity vectors (kMaxRotors), so nothing here allocates after construction.
//
// Rotor i at r_i = (x_i, y_i, z_i) (FRD) with spin s_i (+1 ccw, -1 cw) and effectiveness e_i:
//     T_i = e_i b_i Omega_i^2 along -z_B,  Q_i = e_i d_i Omega_i^2
//     T = sum T_i,  Mx = sum -y_i T_i,  My = sum x_i T_i,  Mz = sum s_i Q_i
// Column i of the effectiveness matrix B is [b_i, -y_i b_i, x_i b_i, s_i d_i] (per rpm^2), so
// U = B diag(e) Omega^2. For the paper's "+" layout B is Eq. 7's K_Omega2U.
#include "rotorftc/math/types.hpp"
#include "rotorftc/model/vehicle_params.hpp"

namespace rotorftc::model {

class Airframe {
 public:
  /// Validates the parameters (throws std::invalid_argument).
  explicit Airframe(const VehicleParams& p);

  int n_rotors() const { return n_; }
  /// Wrench per Omega^2 (rpm^2) of each healthy rotor: 4 x n.
  const EffectivenessMatrix& B() const { return B_; }
  /// U = B diag(e) Omega^2: wrench of rotors at `speed_rpm` with effectiveness `e`.
  Wrench wrench(const RotorVector& speed_rpm, const RotorVector& effectiveness) const {
    if (n_ == 4) {  // the quadrotor with fixed-size (SIMD) products; same numbers as the loop
      const Eigen::Vector4d w = speed_rpm.head<4>();
      return B_.leftCols<4>() * w.cwiseProduct(w).cwiseProduct(effectiveness.head<4>());
    }
    Wrench U = Wrench::Zero();  // column by column: a fixed-size product per rotor
    for (int i = 0; i < n_; ++i)
      U.noalias() += B_.col(i) * (speed_rpm[i] * speed_rpm[i] * effectiveness[i]);
    return U;
  }
  Wrench wrench(const RotorVector& speed_rpm) const {
    if (n_ == 4) {
      const Eigen::Vector4d w = speed_rpm.head<4>();
      return B_.leftCols<4>() * w.cwiseProduct(w);
    }
    Wrench U = Wrench::Zero();
    for (int i = 0; i < n_; ++i) U.noalias() += B_.col(i) * (speed_rpm[i] * speed_rpm[i]);
    return U;
  }
  /// Saturates rotor commands to each rotor's [min, max] (rpm).
  RotorVector saturate(const RotorVector& cmd_rpm) const {
    return cmd_rpm.cwiseMax(speed_min_rpm_).cwiseMin(speed_max_rpm_);
  }

  const RotorVector& speed_min_rpm() const { return speed_min_rpm_; }
  const RotorVector& speed_max_rpm() const { return speed_max_rpm_; }
  const RotorVector& spin() const { return spin_; }  // +1 ccw, -1 cw
  const RotorVector& motor_bandwidth_radps() const { return omega0_; }

  /// Largest thrust, all rotors at their maximum (Eq. 9: 4 b Omega_max^2 for the S500).
  double thrust_max_N() const { return thrust_max_N_; }
  /// Largest |Mx|, |My|, |Mz| the rotors can give about each axis alone, rotors anywhere in their
  /// ranges: min(sum of the positive, sum of the negative column entries times Omega_max^2), and
  /// likewise from Omega_min. For the "+" S500 these are Eq. 10's b l Omega_max^2 and
  /// 2 d Omega_max^2.
  const Vec3& moment_max_Nm() const { return moment_max_Nm_; }

  /// Rotor speeds (rpm) that give thrust m g and no moment with effectiveness e: the
  /// minimum-norm Omega^2 (exact for 4 rotors), negative entries set to 0, then clamped to the
  /// speed limits. For the healthy S500: sqrt(m g / 4 b) = 4408 rpm on every rotor.
  RotorVector hover_speed_rpm(double thrust_N, const RotorVector& effectiveness) const;
  RotorVector hover_speed_rpm(double thrust_N) const {
    return hover_speed_rpm(thrust_N, RotorVector::Ones(n_));
  }

  /// A rotor vector of this airframe's size filled with `v`.
  RotorVector constant(double v) const { return RotorVector::Constant(n_, v); }

 private:
  int n_;
  EffectivenessMatrix B_;
  RotorVector speed_min_rpm_, speed_max_rpm_, spin_, omega0_;
  double thrust_max_N_ = 0.0;
  Vec3 moment_max_Nm_ = Vec3::Zero();
};

}  // namespace rotorftc::model
