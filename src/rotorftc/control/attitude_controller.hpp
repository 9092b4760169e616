#pragma once
// Attitude loop (not spelled out in the paper; docs/controller.md): Euler-angle errors (yaw
// wrapped) -> Euler-rate commands (P gains plus the commanded Euler-rate feedforward) -> body-rate
// command R through the inverse of Eq. 3 at the measured attitude -> rate limits.
#include "rotorftc/math/types.hpp"
#include "rotorftc/param/schema.hpp"

namespace rotorftc::control {

struct AttitudeParams {
  Vec3 gain_1ps{7.0, 7.0, 3.0};          // roll, pitch, yaw P gains (1/s)
  Vec3 rate_limit_radps{3.0, 3.0, 1.5};  // |p|, |q|, |r| command limits
  bool euler_rate_feedforward = true;    // add the commanded Euler rates

  template <class V>
  static void fields(V& v) {
    v.vec3("gain_1ps", &AttitudeParams::gain_1ps, "1/s", param::Range::closed_open(0, 1e3),
           "Euler-angle P gains (roll, pitch, yaw)");
    v.vec3("rate_limit_radps", &AttitudeParams::rate_limit_radps, "rad/s",
           param::Range::open(0, 100), "body-rate command limits");
    v.boolean("euler_rate_feedforward", &AttitudeParams::euler_rate_feedforward,
              "add the commanded Euler rates");
  }
  void validate() const { param::check_fields(*this); }
};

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
