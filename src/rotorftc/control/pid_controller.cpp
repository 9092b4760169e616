#include "rotorftc/control/pid_controller.hpp"

#include <algorithm>
#include <cmath>

#include "rotorftc/control/detail/require.hpp"
#include "rotorftc/math/rotation.hpp"

namespace rotorftc::control {

QuaternionAttitudeControl::QuaternionAttitudeControl(const QuaternionAttitudeParams& params)
    : params_((param::check_fields(params), params)), gain_(params.gain_1ps) {
  // PX4 (AttitudeControl::setProportionalGain): the yaw weight scales the yaw error down, so the
  // yaw gain is divided by it to keep the small-error yaw gain at gain_1ps[2].
  if (params_.yaw_weight > 1e-4) gain_[2] /= params_.yaw_weight;
}

Vec3 QuaternionAttitudeControl::update(const Quat& q, const Quat& qd_full, double yaw_rate_ff) {
  // Reduced attitude: the shortest rotation taking the body z axis to the desired one, applied
  // to the current attitude (roll and pitch first, heading untouched).
  const Vec3 e_z = q * Vec3::UnitZ();
  const Vec3 e_z_d = qd_full * Vec3::UnitZ();
  Quat qd_red = Quat::FromTwoVectors(e_z, e_z_d);
  if (std::abs(qd_red.x()) > 1.0 - 1e-5 || std::abs(qd_red.y()) > 1.0 - 1e-5)
    qd_red = qd_full;  // thrust axes opposite: full attitude control (PX4's corner case)
  else
    qd_red = qd_red * q;
  // The remaining rotation is about the desired z axis; keep yaw_weight of it.
  Quat q_mix = qd_red.inverse() * qd_full;
  if (q_mix.w() < 0.0) q_mix.coeffs() = -q_mix.coeffs();
  const double w = std::clamp(q_mix.w(), -1.0, 1.0), z = std::clamp(q_mix.z(), -1.0, 1.0);
  const double yw = params_.yaw_weight;
  Quat yaw_part(std::cos(yw * std::acos(w)), 0.0, 0.0, std::sin(yw * std::asin(z)));
  yaw_part.normalize();
  const Quat qd = qd_red * yaw_part;
  // Error rotation from q to qd; 2 sin(angle / 2) times the axis, the short way round.
  Quat qe = q.inverse() * qd;
  if (qe.w() < 0.0) qe.coeffs() = -qe.coeffs();
  const Vec3 eq = 2.0 * qe.vec();
  Vec3 rate = eq.cwiseProduct(gain_);
  if (params_.yaw_rate_feedforward) rate += (q.inverse() * Vec3::UnitZ()) * yaw_rate_ff;
  rate = rate.cwiseMax(-params_.rate_limit_radps).cwiseMin(params_.rate_limit_radps);
  status_.error_B = eq;
  status_.rate_cmd_radps = rate;
  return rate;
}

void RatePidParams::validate(double dt_s) const {
  param::check_fields(*this);
  param::with_prefix("dterm_filter.", [&] { dterm_filter.validate(dt_s); });
}

RatePid::RatePid(const RatePidParams& params, double dt_s)
    : params_((params.validate(dt_s), params)), dt_s_(dt_s), filter_(params.dterm_filter, dt_s) {
  reset(Vec3::Zero());
}

void RatePid::reset(const Vec3& gyro) {
  filter_.reset(gyro);
  integral_.setZero();
  status_ = RatePidStatus{};
}

Vec3 RatePid::update(const Vec3& gyro, const Vec3& rate_cmd) {
  filter_.update(gyro);
  const RatePidParams& P = params_;
  const Vec3 e = rate_cmd - gyro;
  const Vec3 accel = filter_.ydot();
  const Vec3 out = P.kp_1ps.cwiseProduct(e) + integral_ - P.kd.cwiseProduct(accel) +
                   P.kff_1ps.cwiseProduct(rate_cmd);
  status_.error_radps = e;
  status_.integral_radps2 = integral_;
  status_.accel_f_radps2 = accel;
  status_.output_radps2 = out;
  return out;
}

void RatePid::update_integral(const AxisSaturation& sat) {
  const RatePidParams& P = params_;
  for (int i = 0; i < 3; ++i) {
    double e = status_.error_radps[i];
    if (sat.positive[i]) e = std::min(e, 0.0);  // no further push into positive saturation
    if (sat.negative[i]) e = std::max(e, 0.0);
    const double f = e / P.i_factor_rate_radps;
    const double i_factor = std::max(0.0, 1.0 - f * f);
    const double next = integral_[i] + i_factor * P.ki_1ps2[i] * e * dt_s_;
    if (std::isfinite(next))
      integral_[i] = std::clamp(next, -P.integral_limit_radps2[i], P.integral_limit_radps2[i]);
  }
  status_.saturation = sat;
}

void PidParams::validate(double dt_s) const {
  param::with_prefix("attitude.", [&] { param::check_fields(attitude); });
  param::with_prefix("rate.", [&] { rate.validate(dt_s); });
}

PidController::PidController(const model::VehicleParams& vehicle, const CascadeParams& outer,
                             const PidParams& pid)
    : outer_(vehicle, (outer.validate(), outer)),
      pid_((pid.validate(outer.dt_s()), pid)),
      inertia_(vehicle.inertia_kgm2),
      attitude_(pid.attitude),
      rate_(pid.rate, outer.dt_s()) {
  tolerance_Nm_ = 1e-9 * outer_.allocation().airframe().moment_max_Nm().cwiseMax(1e-12);
  reset(ControllerObservation{});
}

void PidController::reset(const ControllerObservation& obs) {
  outer_.reset(obs);
  rate_.reset(obs.gyro_B_radps);
  moment_cmd_Nm_.setZero();
}

RotorVector PidController::update(const ControllerObservation& in) {
  if (!outer_.accept(in)) return outer_.last_cmd();  // hold the last command, state untouched
  const PositionSetpoint sp = outer_.position(in);
  const Quat qd = math::quat_from_euler(sp.euler_cmd_rad);
  const Vec3 R = attitude_.update(in.q_WB, qd, sp.euler_rate_ff_radps[2]);
  const Vec3 M = inertia_.cwiseProduct(rate_.update(in.gyro_B_radps, R));
  const double yaw_error = math::wrap_pi(sp.euler_cmd_rad[2] - in.euler_rad[2]);
  const RotorVector& cmd = outer_.allocate(sp, M, yaw_error, R);
  const Vec3 allocated = outer_.allocation().status().wrench_allocated.tail<3>();
  rate_.update_integral(AxisSaturation::from(M, allocated, tolerance_Nm_));
  moment_cmd_Nm_ = M;
  return cmd;
}

std::vector<std::string> PidController::telemetry_names() const {
  return OuterLoops::telemetry_names({"att_err_x", "att_err_y", "att_err_z", "rate_int_p_radps2",
                                      "rate_int_q_radps2", "rate_int_r_radps2", "pdot_f_radps2",
                                      "qdot_f_radps2", "rdot_f_radps2", "moment_sat_x",
                                      "moment_sat_y", "moment_sat_z"});
}

void PidController::write_telemetry(double* o) const {
  const RatePidStatus& rs = rate_.status();
  detail::TelemetryWriter w(o);
  outer_.put_telemetry(w);
  w.put3(attitude_.status().error_B);
  w.put3(rs.integral_radps2);
  w.put3(rs.accel_f_radps2);
  for (int k = 0; k < 3; ++k) w.put(rs.saturation.sign(k));
}

}  // namespace rotorftc::control
