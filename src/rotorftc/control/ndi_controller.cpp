#include "rotorftc/control/ndi_controller.hpp"

#include <cmath>

#include "rotorftc/control/detail/require.hpp"

namespace rotorftc::control {

void NdiParams::validate(double dt_s) const {
  param::check_fields(*this);
  detail::require_each(
      rate_gain_1ps, [&](double k) { return k * dt_s < 1.0; }, "rate_gain_1ps",
      "a gain below the controller rate (K dt < 1)");
}

NdiRateController::NdiRateController(const NdiParams& params, const model::VehicleParams& vehicle,
                                     double dt_s)
    : params_((params.validate(dt_s), params)),
      dt_s_(dt_s),
      inertia_(vehicle.inertia_kgm2),
      drag_rot_(vehicle.drag_rotational_Nms2),
      airframe_(vehicle),
      motor_gain_(vehicle.motor_gain),
      actuator_decay_((-dt_s * airframe_.motor_bandwidth_radps()).array().exp().matrix()) {
  // Rounding of the allocator's inverse is ~1e-15 of the moments; anything above 1e-9 of the
  // largest moment is a real shortfall.
  tolerance_Nm_ = 1e-9 * airframe_.moment_max_Nm().cwiseMax(1e-12);
  reset(airframe_.hover_speed_rpm(vehicle.mass_kg * vehicle.gravity_mps2));
}

void NdiRateController::reset(const RotorVector& rotor_rpm) {
  rotor_model_rpm_ = rotor_rpm;
  integral_.setZero();
  last_error_.setZero();
  status_ = NdiStatus{};
  status_.rotor_model_rpm = rotor_model_rpm_;
}

Vec3 NdiRateController::rotor_momentum(const RotorVector& rpm) const {
  return airframe_.rotor_momentum(rpm);  // along each rotor's axis (-z_B for axial rotors)
}

Vec3 NdiRateController::moment_for(const Vec3& nu, const Vec3& w, const RotorVector& rpm) const {
  // J nu = M + moment_balance(w, M = 0): the rotational dynamics solved for M.
  const Vec3 h = params_.gyroscopic ? rotor_momentum(rpm) : Vec3::Zero();
  const Vec3 k = params_.rotational_drag ? drag_rot_ : Vec3::Zero();
  return inertia_.cwiseProduct(nu) - model::moment_balance(inertia_, k, w, Vec3::Zero(), h);
}

Vec3 NdiRateController::update(const Vec3& gyro, const Vec3& rate_cmd, const RotorVector& rotor,
                               bool has_rotor_speed) {
  const Vec3 e = rate_cmd - gyro;
  last_error_ = e;
  const Vec3 nu = params_.rate_gain_1ps.cwiseProduct(e) + integral_;
  const bool measured = has_rotor_speed && params_.use_measured_rotor_speed;
  const RotorVector& rpm = measured ? rotor : rotor_model_rpm_;
  const Vec3 m = moment_for(nu, gyro, rpm);
  status_.nu_radps2 = nu;
  status_.integral_radps2 = integral_;
  status_.moment_inertial_Nm = inertia_.cwiseProduct(nu);
  status_.moment_coupling_Nm = m - status_.moment_inertial_Nm;
  status_.moment_cmd_Nm = m;
  status_.rotor_model_rpm = rpm;
  return m;
}

void NdiRateController::commit(const RotorVector& rotor_cmd_rpm, const Vec3& moment_allocated_Nm) {
  const RotorVector target = motor_gain_ * rotor_cmd_rpm;
  rotor_model_rpm_ = target + actuator_decay_.cwiseProduct(rotor_model_rpm_ - target);
  status_.saturation =
      AxisSaturation::from(status_.moment_cmd_Nm, moment_allocated_Nm, tolerance_Nm_);
  // Integral with conditional anti-windup: an axis allocation could not follow in the direction
  // of the error stops integrating; then the limit.
  for (int i = 0; i < 3; ++i) {
    double e = last_error_[i];
    if (status_.saturation.positive[i]) e = std::min(e, 0.0);
    if (status_.saturation.negative[i]) e = std::max(e, 0.0);
    const double lim = params_.rate_integral_limit_radps2[i];
    integral_[i] =
        std::clamp(integral_[i] + dt_s_ * params_.rate_integral_gain_1ps2[i] * e, -lim, lim);
  }
}

NdiController::NdiController(const model::VehicleParams& vehicle, const CascadeParams& outer,
                             const NdiParams& ndi)
    : outer_(vehicle, (outer.validate(), outer)),
      attitude_(outer.attitude),
      rate_(ndi, vehicle, outer.dt_s()) {
  reset(ControllerObservation{});
}

void NdiController::reset(const ControllerObservation& obs) { rate_.reset(outer_.reset(obs)); }

RotorVector NdiController::update(const ControllerObservation& in) {
  if (!outer_.accept(in)) return outer_.last_cmd();  // hold the last command, state untouched
  const PositionSetpoint sp = outer_.position(in);
  const Vec3 R = attitude_.update(in.euler_rad, sp.euler_cmd_rad, sp.euler_rate_ff_radps);
  const Vec3 M = rate_.update(in.gyro_B_radps, R, in.rotor_speed_rpm, in.has_rotor_speed);
  const RotorVector& cmd = outer_.allocate(sp, M, attitude_.status().euler_error_rad[2], R);
  rate_.commit(cmd, outer_.allocation().status().wrench_allocated.tail<3>());
  return cmd;
}

std::vector<std::string> NdiController::telemetry_names() const {
  return OuterLoops::telemetry_names({"nu_p_radps2", "nu_q_radps2", "nu_r_radps2",
                                      "nu_int_p_radps2", "nu_int_q_radps2", "nu_int_r_radps2",
                                      "m_coupling_x_Nm", "m_coupling_y_Nm", "m_coupling_z_Nm",
                                      "moment_sat_x", "moment_sat_y", "moment_sat_z"});
}

void NdiController::write_telemetry(double* o) const {
  const NdiStatus& ns = rate_.status();
  detail::TelemetryWriter w(o);
  outer_.put_telemetry(w);
  w.put3(ns.nu_radps2);
  w.put3(ns.integral_radps2);
  w.put3(ns.moment_coupling_Nm);
  for (int k = 0; k < 3; ++k) w.put(ns.saturation.sign(k));
}

}  // namespace rotorftc::control
