#include "rotorftc/control/indi.hpp"

namespace rotorftc::control {

void IndiParams::validate(double dt_s) const {
  param::with_prefix("filter.", [&] { filter.validate(dt_s); });
}

IndiRateController::IndiRateController(const IndiParams& params,
                                       const model::VehicleParams& vehicle, double dt_s)
    : params_((params.validate(dt_s), params)),
      inertia_(vehicle.inertia_kgm2),
      airframe_(vehicle),
      motor_gain_(vehicle.motor_gain),
      actuator_decay_((-dt_s * airframe_.motor_bandwidth_radps()).array().exp().matrix()),
      gyro_filter_(params.filter, dt_s),
      moment_filter_(params.filter, dt_s) {
  reset(Vec3::Zero(), airframe_.hover_speed_rpm(vehicle.mass_kg * vehicle.gravity_mps2));
}

void IndiRateController::reset(const Vec3& gyro_B_radps, const RotorVector& rotor_rpm) {
  actuator_rpm_ = rotor_rpm;
  moment_applied_ = actuator_moment(rotor_rpm);
  gyro_filter_.reset(gyro_B_radps);
  moment_filter_.reset(moment_applied_);
  status_ = IndiStatus{};
  status_.rates_f_radps = gyro_B_radps;
  status_.moment_fb_Nm = moment_applied_;
  status_.moment_cmd_Nm = moment_applied_;
  status_.actuator_model_rpm = actuator_rpm_;
}

Vec3 IndiRateController::update(const Vec3& gyro_B_radps, const Vec3& v_radps2,
                                const RotorVector& rotor_speed_rpm, bool has_rotor_speed) {
  gyro_filter_.update(gyro_B_radps);  // Eq. 19
  Vec3 u_fb;
  if (params_.feedback == IndiFeedback::kFilteredActuator) {
    const bool measured = has_rotor_speed && params_.use_measured_rotor_speed;
    moment_filter_.update(actuator_moment(measured ? rotor_speed_rpm : actuator_rpm_));
    u_fb = moment_filter_.y();
  } else {
    u_fb = moment_applied_;  // U_c(k-1)
  }
  const Vec3 u = increment(u_fb, v_radps2, gyro_filter_.ydot(), inertia_);  // Eq. 18
  status_.rates_f_radps = gyro_filter_.y();
  status_.xdot_f_radps2 = gyro_filter_.ydot();
  status_.moment_fb_Nm = u_fb;
  status_.moment_cmd_Nm = u;
  status_.actuator_model_rpm = actuator_rpm_;
  return u;
}

void IndiRateController::commit(const Vec3& moment_applied_Nm, const RotorVector& rotor_cmd_rpm) {
  moment_applied_ = moment_applied_Nm;
  // Eq. 5 stepped exactly over one controller period with the command held.
  const RotorVector target = motor_gain_ * rotor_cmd_rpm;
  actuator_rpm_ = target + actuator_decay_.cwiseProduct(actuator_rpm_ - target);
}

}  // namespace rotorftc::control
