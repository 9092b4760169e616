#include "rotorftc/control/cascade_controller.hpp"

#include <cmath>

#include "rotorftc/control/detail/cascade_telemetry.hpp"
#include "rotorftc/control/detail/require.hpp"
#include "rotorftc/math/finite.hpp"

namespace rotorftc::control {

void CascadeParams::validate() const {
  param::check_fields(*this);
  param::with_prefix("indi.", [&] { indi.validate(dt_s()); });
  param::with_prefix("mrac.", [&] { mrac.validate(dt_s()); });
}

CascadeController::CascadeController(const model::VehicleParams& vehicle,
                                     const CascadeParams& params)
    : params_((params.validate(), params)),
      dt_s_(params.dt_s()),
      position_(params.position, vehicle, params.dt_s()),
      attitude_(params.attitude),
      mrac_(params.mrac, params.dt_s()),
      indi_(params.indi, vehicle, params.dt_s()),
      allocator_(params.allocation, model::Airframe(vehicle)),
      hover_rpm_(allocator_.airframe().hover_speed_rpm(vehicle.mass_kg * vehicle.gravity_mps2)),
      last_cmd_rpm_(hover_rpm_),
      thrust_filter_alpha_(
          1.0 - std::exp(-params.dt_s() / std::max(params.thrust_available_filter_s, 1e-9))) {
  ControllerObservation obs;
  reset(obs);
}

void CascadeController::reset(const ControllerObservation& obs) {
  const RotorVector rotor = obs.has_rotor_speed ? obs.rotor_speed_rpm : hover_rpm_;
  position_.reset();
  mrac_.reset(obs.gyro_B_radps);
  indi_.reset(obs.gyro_B_radps, rotor);
  last_cmd_rpm_ = rotor;
  thrust_available_N_ = std::numeric_limits<double>::infinity();
  input_valid_ = true;
  p_ref_W_m_ = obs.ref.p_W_m;
  euler_cmd_rad_ = obs.euler_rad;
  rate_cmd_radps_ = Vec3::Zero();
}

RotorVector CascadeController::update(const ControllerObservation& in) {
  const TrajectoryPoint& ref = in.ref;
  const bool ok = observation_finite(in);
  input_valid_ = ok;
  if (!ok) return last_cmd_rpm_;  // hold the last command, state untouched

  // Position loop (Eq. 26-27) and inversion of Eq. 1.
  const PositionSetpoint sp = position_.update(in.p_W_m, in.v_W_mps, ref, thrust_available_N_);
  // Attitude loop -> body-rate command R.
  const Vec3 R = attitude_.update(in.euler_rad, sp.euler_cmd_rad, sp.euler_rate_ff_radps);
  // Robust MRAC pseudo-control (Eq. 20-25), INDI (Eq. 18).
  const Vec3 v = mrac_.update(in.gyro_B_radps, R);
  const Vec3 M = indi_.update(in.gyro_B_radps, v, in.rotor_speed_rpm, in.has_rotor_speed);
  // Limits (Eq. 9-10), mixer (Eq. 8), speed limits.
  const PositionStatus& ps = position_.status();
  const bool avail_limited = ps.thrust_limited && ps.thrust_limit_N < position_.thrust_max_N();
  const double thrust_cmd = avail_limited ? position_.thrust_max_N() : sp.thrust_N;
  const RotorVector cmd = allocator_.allocate(thrust_cmd, M, attitude_.status().euler_error_rad[2]);
  const AllocationStatus& as = allocator_.status();
  indi_.commit(as.wrench_allocated.tail<3>(), cmd);
  last_cmd_rpm_ = cmd;
  if (params_.thrust_limit_from_allocation) {
    if (std::isfinite(thrust_available_N_))
      thrust_available_N_ += thrust_filter_alpha_ * (as.thrust_available_N - thrust_available_N_);
    else
      thrust_available_N_ = as.thrust_available_N;
  }
  p_ref_W_m_ = ref.p_W_m;
  euler_cmd_rad_ = sp.euler_cmd_rad;
  rate_cmd_radps_ = R;
  return cmd;
}

std::vector<std::string> CascadeController::telemetry_names() const {
  return detail::cascade_telemetry_names(
      {"xm_p_radps",         "xm_q_radps",      "xm_r_radps",         "xhat_p_radps",
       "xhat_q_radps",       "xhat_r_radps",    "xdot_f_p_radps2",    "xdot_f_q_radps2",
       "xdot_f_r_radps2",    "v_p_radps2",      "v_q_radps2",         "v_r_radps2",
       "u_ad_p_radps2",      "u_ad_q_radps2",   "u_ad_r_radps2",      "theta_hat_p_1ps",
       "theta_hat_q_1ps",    "theta_hat_r_1ps", "sigma_hat_p_radps2", "sigma_hat_q_radps2",
       "sigma_hat_r_radps2", "omega_hat_p",     "omega_hat_q",        "omega_hat_r"});
}

void CascadeController::write_telemetry(double* o) const {
  const MracStatus& ms = mrac_.status();
  const Wrench& U = allocator_.status().wrench_limited;
  detail::TelemetryWriter w(o);
  detail::put_cascade_telemetry(w, p_ref_W_m_, euler_cmd_rad_, rate_cmd_radps_, U);
  w.put3(ms.xm_radps);
  w.put3(ms.xhat_radps);
  w.put3(indi_.status().xdot_f_radps2);
  w.put3(ms.v_radps2);
  w.put3(ms.u_ad_radps2);
  w.put3(ms.theta_hat_1ps);
  w.put3(ms.sigma_hat_radps2);
  w.put3(ms.omega_hat);
}

}  // namespace rotorftc::control
