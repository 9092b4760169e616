#pragma once
// Attitude loop (not spelled out in the paper; docs/controller.md): Euler-angle errors (yaw
// wrapped) -> Euler-rate commands (P gains plus the commanded Euler-rate feedforward) -> body-rate
// command R through the inverse of Eq. 3 at the measured attitude -> rate limits.
#include "rotorftc/control/params.hpp"
#include "rotorftc/math/types.hpp"
#include "rotorftc/param/schema.hpp"

namespace rotorftc::control {

struct AttitudeStatus {
  Vec3 euler_error_rad = Vec3::Zero();       // [phi, theta, psi] command - measured, psi wrapped
  Vec3 euler_rate_cmd_radps = Vec3::Zero();  // Euler-rate command
  Vec3 rate_cmd_radps = Vec3::Zero();        // body-rate command R (after limits)
  bool rate_limited = false;
};

class AttitudeController {
 public:
  explicit AttitudeController(const AttitudeParams& params);

  /// Body-rate command R (rad/s). `euler_rate_ff` is the commanded Euler-rate feedforward.
  Vec3 update(const Vec3& euler_rad, const Vec3& euler_cmd_rad, const Vec3& euler_rate_ff_radps);

  const AttitudeStatus& status() const { return status_; }
  const AttitudeParams& params() const { return params_; }

 private:
  AttitudeParams params_;
  AttitudeStatus status_;
};

}  // namespace rotorftc::control
