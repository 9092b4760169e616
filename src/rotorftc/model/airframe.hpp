#pragma once
// Rotor geometry -> effectiveness -> wrench: the one effectiveness model of the plant and of every
// controller, after PX4's ActuatorEffectivenessRotors. Built once from VehicleParams; per-rotor
// values live in fixed-capacity matrices (kMaxRotors), so nothing here allocates after
// construction.
//
// Rotor i at r_i (FRD) with unit thrust axis a_i (default -z_B), spin s_i (+1 ccw, -1 cw),
// coefficients b_i, d_i and effectiveness e_i, at speed Omega_i (rpm):
//     F_i = e_i b_i Omega_i^2 a_i                              (thrust)
//     M_i = r_i x F_i - s_i e_i d_i Omega_i^2 a_i              (thrust moment + drag torque)
//     h_i = s_i J_T (2 pi / 60) Omega_i a_i                    (angular momentum, N m s)
// The wrench the controllers allocate is U = [T, Mx, My, Mz] with T = -F_z (thrust along -z_B):
// column i of B is [-a_z b, M_i / Omega_i^2] (per rpm^2). The force across z_B (F_x, F_y; zero
// unless a rotor is canted) is lateral_B(). With a_i = -z_B, column i is
// [b_i, -y_i b_i, x_i b_i, s_i d_i]: for the paper's "+" layout B is Eq. 7's K_Omega2U.
#include "rotorftc/math/types.hpp"
#include "rotorftc/model/rigid_body.hpp"
#include "rotorftc/model/vehicle_params.hpp"

namespace rotorftc::model {

/// Body force across z_B [F_x, F_y] per rotor, per unit of Omega_i^2 (canted rotors).
using LateralMatrix = Eigen::Matrix<double, 2, Eigen::Dynamic, Eigen::ColMajor, 2, kMaxRotors>;
/// One body-frame 3-vector per rotor (axes, hub positions, angular momentum per rpm).
using AxisMatrix = Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::ColMajor, 3, kMaxRotors>;

class Airframe {
 public:
  /// Validates the parameters (throws std::invalid_argument).
  explicit Airframe(const VehicleParams& p);

  int n_rotors() const { return n_; }
  /// Wrench per Omega^2 (rpm^2) of each healthy rotor: 4 x n.
  const EffectivenessMatrix& B() const { return B_; }
  /// Body force across z_B [F_x, F_y] per Omega^2 (rpm^2) of each healthy rotor: 2 x n, zero
  /// unless a rotor's axis is tilted (has_lateral_force()).
  const LateralMatrix& lateral_B() const { return lateral_; }
  bool has_lateral_force() const { return lateral_force_; }
  /// Every rotor thrusts along -z_B: the plant keeps the scalar forms of the axial model.
  bool axial() const { return axial_; }
  /// Rotor i's unit thrust axis and hub position (body FRD).
  Vec3 axis(int i) const { return axes_.col(i); }
  Vec3 position_m(int i) const { return positions_.col(i); }
  /// Angular momentum per rpm of each rotor (N m s / rpm): column i is s_i J_T (2 pi / 60) a_i.
  const AxisMatrix& momentum_per_rpm() const { return momentum_; }
  /// The rotors' angular momentum h (N m s, body) at `speed_rpm`.
  Vec3 rotor_momentum(const RotorVector& speed_rpm) const {
    Vec3 h = Vec3::Zero();
    for (int i = 0; i < n_; ++i) h += momentum_.col(i) * speed_rpm[i];
    return h;
  }
  /// Mass, gravity, inertia and rotational drag of the vehicle (the rotational dynamics:
  /// model/rigid_body.hpp).
  const RigidBody& body() const { return body_; }
  double rotor_inertia_kgm2() const { return rotor_inertia_; }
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
  /// Replaces the speed limits (rpm, per rotor) and recomputes thrust_max_N / moment_max_Nm.
  /// Throws std::invalid_argument unless 0 <= min < max for every rotor.
  void set_speed_limits(const RotorVector& min_rpm, const RotorVector& max_rpm);
  /// The check of set_speed_limits for n rotors (std::invalid_argument "speed_limits...").
  static void check_speed_limits(int n, const RotorVector& min_rpm, const RotorVector& max_rpm);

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
  void compute_bounds();

  int n_;
  EffectivenessMatrix B_;
  LateralMatrix lateral_;
  AxisMatrix axes_, positions_, momentum_;
  bool lateral_force_ = false, axial_ = true;
  RigidBody body_;
  double rotor_inertia_ = 0.0;
  RotorVector speed_min_rpm_, speed_max_rpm_, spin_, omega0_;
  double thrust_max_N_ = 0.0;
  Vec3 moment_max_Nm_ = Vec3::Zero();
};

}  // namespace rotorftc::model
