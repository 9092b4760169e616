#include "rotorftc/control/attitude_controller.hpp"

#include "rotorftc/math/rotation.hpp"

namespace rotorftc::control {

AttitudeController::AttitudeController(const AttitudeParams& params) : params_(params) {
  params_.validate();
}

Vec3 AttitudeController::update(const Vec3& euler, const Vec3& euler_cmd, const Vec3& ff) {
  Vec3 e = euler_cmd - euler;
  if (e[2] > kPi || e[2] <= -kPi) e[2] = math::wrap_pi(e[2]);  // shorter way round
  Vec3 euler_rate = params_.gain_1ps.cwiseProduct(e);
  if (params_.euler_rate_feedforward) euler_rate += ff;
  // Inverse of Eq. 3 at the measured attitude.
  const Vec3 R_unlim = math::body_rates_from_euler_rates(euler, euler_rate);
  const Vec3 R = R_unlim.cwiseMax(-params_.rate_limit_radps).cwiseMin(params_.rate_limit_radps);
  status_.euler_error_rad = e;
  status_.euler_rate_cmd_radps = euler_rate;
  status_.rate_cmd_radps = R;
  status_.rate_limited = (R - R_unlim).cwiseAbs().maxCoeff() > 0.0;
  return R;
}

}  // namespace rotorftc::control
