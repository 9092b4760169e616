#pragma once
// Control allocation for any rotor layout: thrust and moment limits (Eq. 9-10, generalised by
// model::Airframe) before the mixer, rotor speed limits after it. With P = pinv(B diag(e)) (the
// inverse for 4 rotors: Eq. 8), Omega^2 = c t + r + alpha y, where t = P e_T is the thrust
// direction (Omega^2 per newton, no moment), c the thrust, r = P [0, Mx, My, 0] the roll/pitch
// part, y = P [0, 0, 0, Mz] the yaw part and alpha the fraction of yaw kept. Three ways to
// handle a wrench the rotors cannot give:
//  - kClamp (the paper): clamp each Omega_i^2 to [min^2, max^2]; every axis is distorted.
//  - kThrustLast: keep roll, pitch and yaw; shift thrust as far as needed; if no thrust fits,
//    keep the largest yaw fraction that fits at some thrust.
//  - kYawLast: keep roll/pitch, and thrust before yaw, but only while the yaw error is small:
//    the yaw fraction kept is at least |yaw error| / yaw_error_budget_rad, so yaw lends thrust
//    for short transients (a weakened rotor spinning up) and takes its authority back as its
//    error grows (thrust is then shifted as in kThrustLast).
// In every mode roll/pitch that do not fit at any thrust are scaled down and yaw dropped. This is
// PX4's sequential desaturation (pseudo-inverse, then thrust and yaw as the desaturation
// directions), written for per-rotor speed limits; docs/controller.md has the derivation.
#include <array>

#include "rotorftc/control/params.hpp"
#include "rotorftc/control/control_allocator.hpp"
#include "rotorftc/model/airframe.hpp"
#include "rotorftc/param/schema.hpp"

namespace rotorftc::control {

struct AllocationStatus {
  Wrench wrench_limited = Wrench::Zero();    // [T, M] after the Eq. 9-10 limits
  Wrench wrench_allocated = Wrench::Zero();  // B diag(e) Omega_cmd^2 (the allocator's model)
  RotorVector rotor_cmd_rpm;
  bool moment_limited = false;      // Eq. 9-10 limits were active
  bool rotor_saturated = false;     // the wrench did not fit: shifted, scaled or clamped
  double yaw_scale = 1.0;           // kThrustLast, kYawLast: fraction of the yaw moment kept
  double thrust_available_N = 0.0;  // largest thrust that fits with the moments to be kept
  double thrust_shift_N = 0.0;      // kThrustLast, kYawLast: allocated minus commanded thrust
};

class Allocator final : public ControlAllocator {
 public:
  /// `airframe` is the controller's model of the rotors (copied).
  Allocator(const AllocationParams& params, const model::Airframe& airframe);

  /// The effectiveness the allocation assumes (default: every rotor healthy); recomputes P.
  /// Allocation-free; for an estimate that changes every step.
  void set_effectiveness(const RotorVector& effectiveness) override;
  /// New speed limits: the rotor bounds and the Eq. 9-10 thrust and moment limits.
  void set_limits(const RotorVector& min_rpm, const RotorVector& max_rpm) override;
  /// The interface's allocate: [T, M] with the yaw error of set_yaw_error (kYawLast).
  const RotorVector& allocate(const Wrench& wrench) override {
    return allocate_ref(wrench[0], wrench.tail<3>(), yaw_error_rad_);
  }
  Wrench allocated_wrench() const override { return status_.wrench_allocated; }
  int n_rotors() const override { return n_; }
  /// Heading error (command minus measured, rad) the interface's allocate uses (kYawLast).
  void set_yaw_error(double yaw_error_rad) { yaw_error_rad_ = yaw_error_rad; }

  /// Thrust (N) and body moment (N m) -> rotor speed commands (rpm). `yaw_error_rad` (command
  /// minus measured heading) is used by kYawLast only. Never throws.
  RotorVector allocate(double thrust_N, const Vec3& moment_Nm, double yaw_error_rad = 0.0) {
    return allocate_ref(thrust_N, moment_Nm, yaw_error_rad);
  }

  const AllocationStatus& status() const { return status_; }
  const model::Airframe& airframe() const { return airframe_; }
  const EffectivenessMatrix& B_effective() const { return B_eff_; }

 private:
  using Row = std::array<double, kMaxRotors>;
  const RotorVector& allocate_ref(double thrust_N, const Vec3& moment_Nm, double yaw_error_rad);
  void set_bounds();
  /// [max_i (lo_i - m_i) / t_i, min_i (hi_i - m_i) / t_i]: the thrusts at which m fits.
  template <int N>
  void thrust_interval(const Row& m, double* c_lo, double* c_hi) const;
  /// allocate() for N rotors known at compile time (loops unrolled; 0: n_ at run time).
  template <int N>
  const RotorVector& allocate_n(double thrust_N, const Vec3& moment_Nm, double yaw_error_rad);

  AllocationParams params_;
  model::Airframe airframe_;
  int n_;
  EffectivenessMatrix B_eff_;
  Eigen::Matrix<double, Eigen::Dynamic, 4, Eigen::ColMajor, kMaxRotors, 4> P_;
  Row lo_{}, hi_{};         // Omega^2 bounds (rpm^2) per rotor
  Row t_{}, inv_t_{};       // thrust direction P e_T and its inverse (0 where t_i <= 0)
  Row pr_{}, pp_{}, py_{};  // P's roll, pitch and yaw columns
  double inv_yaw_budget_ = 1.0;
  double yaw_error_rad_ = 0.0;
  RotorVector e_;  // the effectiveness set last
  AllocationStatus status_;
};

}  // namespace rotorftc::control
