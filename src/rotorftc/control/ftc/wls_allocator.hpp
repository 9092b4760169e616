#pragma once
// Weighted least-squares control allocation with box constraints, solved by an active-set method
// (Harkegard 2002, the allocation of Smeur et al.'s INDI in Paparazzi; written here from the
// method, not from that code):
//
//   min_u  || W_v (B_n u - nu_n) ||^2 + eps || u - u_pref ||^2,   u_min <= u <= 1
//
// u_i = Omega_i^2 / Omega_max,i^2 (normalised squared speed), B_n = diag(1/m, 1/I) B diag(e_hat)
// diag(Omega_max^2): wrench rows in accelerations (m/s^2, rad/s^2), so the weights compare like
// with like. Large weight ratios give priorities: roll/pitch > thrust > yaw by default, so yaw is
// the first thing given up when the wrench does not fit. Fixed-size storage, allocation-free.
#include "rotorftc/control/ftc/params.hpp"
#include "rotorftc/control/control_allocator.hpp"
#include "rotorftc/model/airframe.hpp"
#include "rotorftc/param/schema.hpp"

namespace rotorftc::control::ftc {

using RotorMatrix =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxRotors, kMaxRotors>;

struct WlsResult {
  RotorVector u;              // normalised squared speeds
  RotorVector omega_cmd_rpm;  // sqrt(u) Omega_max
  Wrench wrench;              // B diag(e_hat) Omega^2 (N, N m): what the estimate says it gives
  int iterations = 0;
  bool converged = false;
};

class WlsAllocator final : public ControlAllocator {
 public:
  /// `airframe`: the controller's model (B, speed limits, mass and inertia for the row scaling).
  WlsAllocator(const model::Airframe& airframe, const WlsParams& params);

  /// Effectiveness estimate used in B_n (1 healthy, 0 lost), clamped to [0, 1].
  void set_effectiveness(const RotorVector& e_hat) override;
  const RotorVector& effectiveness() const { return e_hat_; }
  /// New speed limits (rpm): the normalisation Omega_max^2 and the lower bounds u_min.
  void set_limits(const RotorVector& min_rpm, const RotorVector& max_rpm) override;
  /// The interface's allocate: the weights of set_weights (default params().weights()) and the
  /// preferred squares of set_preferred (default 0.5 for every rotor).
  const RotorVector& allocate(const Wrench& wrench) override {
    if (u_pref_.size() != n_) u_pref_ = RotorVector::Constant(n_, 0.5);
    return allocate(wrench, weights_, u_pref_).omega_cmd_rpm;
  }
  Wrench allocated_wrench() const override { return res_.wrench; }
  int n_rotors() const override { return n_; }
  void set_weights(const Wrench& weights) { weights_ = weights; }
  void set_preferred(const RotorVector& u_pref) { u_pref_ = u_pref; }

  /// Solve for the wrench (N, N m) with the given per-row weights (a zero weight drops the row).
  /// u_pref: preferred normalised squares (regularisation target); warm start from the last
  /// solution. Never throws.
  const WlsResult& allocate(const Wrench& wrench, const Wrench& weights, const RotorVector& u_pref);

  /// The wrench the airframe gives at normalised squared speeds u (with e_hat).
  Wrench wrench_of(const RotorVector& u) const;
  const WlsResult& result() const { return res_; }
  const WlsParams& params() const { return params_; }
  int n() const { return n_; }
  const RotorVector& u_min() const { return u_min_; }

 private:
  int n_;
  WlsParams params_;
  EffectivenessMatrix B_;  // healthy, per rpm^2
  Wrench weights_ = WlsParams{}.weights();
  RotorVector u_pref_;
  Eigen::Matrix<double, 4, Eigen::Dynamic, 0, 4, kMaxRotors> Bn_;  // healthy, normalised
  Eigen::Matrix<double, 4, Eigen::Dynamic, 0, 4, kMaxRotors> Be_;  // with e_hat
  Wrench row_scale_;                                               // 1/m, 1/Ixx, 1/Iyy, 1/Izz
  RotorVector w2max_, u_min_, e_hat_;
  RotorVector u_;  // warm start
  WlsResult res_;
};

}  // namespace rotorftc::control::ftc
