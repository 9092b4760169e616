#pragma once
// Control allocation: thrust and moment limits (Eq. 9-10) before the mixer (Eq. 8), rotor speed
// limits (Sec. 2e) after it. With Omega^2 = c 1 + r + alpha y (c the thrust share per rotor, r the
// roll/pitch part, y the yaw part of Eq. 8, alpha the fraction of yaw kept), three ways to handle
// a wrench the four rotors cannot give:
//  - kClamp (the paper): clamp each Omega_i^2 to [min^2, max^2]; every axis is distorted.
//  - kThrustLast: keep roll, pitch and yaw; shift thrust as far as needed; if no thrust fits,
//    keep the largest yaw fraction that fits at some thrust.
//  - kYawLast: keep roll/pitch, and thrust before yaw, but only while the yaw error is small:
//    the yaw fraction kept is at least |yaw error| / yaw_error_budget_rad, so yaw lends thrust
//    for short transients (a weakened rotor spinning up) and takes its authority back as its
//    error grows (thrust is then shifted as in kThrustLast).
// In every mode roll/pitch that do not fit at any thrust are scaled down and yaw dropped.
#include "rotorftc/model/mixer.hpp"
#include "rotorftc/model/vehicle_params.hpp"

namespace rotorftc::control {

enum class AllocationMode { kClamp, kThrustLast, kYawLast };

struct AllocationParams {
  AllocationMode mode = AllocationMode::kThrustLast;
  double yaw_error_budget_rad = 0.15;  // kYawLast: yaw error at which yaw takes full priority

  void validate() const;
};

struct AllocationStatus {
  model::Wrench wrench_limited = model::Wrench::Zero();    // [T, M] after the Eq. 9-10 limits
  model::Wrench wrench_allocated = model::Wrench::Zero();  // K Omega_cmd^2 (healthy model)
  Vec4 rotor_cmd_rpm = Vec4::Zero();
  bool moment_limited = false;       // Eq. 9-10 limits were active
  bool rotor_saturated = false;      // the wrench did not fit: shifted, scaled or clamped
  bool rotor_at_max = false;         // some rotor command at Omega_max
  double yaw_scale = 1.0;            // kThrustLast, kYawLast: fraction of the yaw moment kept
  double thrust_available_N = 0.0;   // largest thrust that fits with the moments to be kept
  double thrust_shift_N = 0.0;       // kThrustLast, kYawLast: allocated minus commanded thrust
};

class Allocator {
 public:
  Allocator(const AllocationParams& params, const model::VehicleParams& vehicle);

  /// Thrust (N) and body moment (N m) -> rotor speed commands (rpm). `yaw_error_rad` (command
  /// minus measured heading) is used by kYawLast only. Never throws.
  Vec4 allocate(double thrust_N, const Vec3& moment_Nm, double yaw_error_rad = 0.0);

  const AllocationStatus& status() const { return status_; }
  const model::Mixer& mixer() const { return mixer_; }

 private:
  AllocationParams params_;
  model::Mixer mixer_;
  double lo_ = 0.0, hi_ = 0.0;   // Omega^2 bounds (rpm^2)
  double inv_yaw_budget_ = 1.0;
  double thrust_per_share_ = 0.0;
  AllocationStatus status_;
};

}  // namespace rotorftc::control
