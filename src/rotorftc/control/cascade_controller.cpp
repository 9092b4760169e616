#include "rotorftc/control/cascade_controller.hpp"

namespace rotorftc::control {

CascadeController::CascadeController(const model::VehicleParams& vehicle,
                                     const CascadeParams& params)
    : outer_(vehicle, (params.validate(), params)),
      attitude_(params.attitude),
      mrac_(params.mrac, params.dt_s()),
      indi_(params.indi, vehicle, params.dt_s()) {
  reset(ControllerObservation{});
}

void CascadeController::reset(const ControllerObservation& obs) {
  const RotorVector& rotor = outer_.reset(obs);
  mrac_.reset(obs.gyro_B_radps);
  indi_.reset(obs.gyro_B_radps, rotor);
}

RotorVector CascadeController::update(const ControllerObservation& in) {
  if (!outer_.accept(in)) return outer_.last_cmd();  // hold the last command, state untouched
  // Position loop (Eq. 26-27) and inversion of Eq. 1.
  const PositionSetpoint sp = outer_.position(in);
  // Attitude loop -> body-rate command R.
  const Vec3 R = attitude_.update(in.euler_rad, sp.euler_cmd_rad, sp.euler_rate_ff_radps);
  // Robust MRAC pseudo-control (Eq. 20-25), INDI (Eq. 18).
  const Vec3 v = mrac_.update(in.gyro_B_radps, R);
  const Vec3 M = indi_.update(in.gyro_B_radps, v, in.rotor_speed_rpm, in.has_rotor_speed);
  // Limits (Eq. 9-10), mixer (Eq. 8), speed limits; the available thrust fed back.
  const RotorVector& cmd = outer_.allocate(sp, M, attitude_.status().euler_error_rad[2], R);
  indi_.commit(outer_.allocation().status().wrench_allocated.tail<3>(), cmd);
  return cmd;
}

std::vector<std::string> CascadeController::telemetry_names() const {
  return OuterLoops::telemetry_names(
      {"xm_p_radps",         "xm_q_radps",      "xm_r_radps",         "xhat_p_radps",
       "xhat_q_radps",       "xhat_r_radps",    "xdot_f_p_radps2",    "xdot_f_q_radps2",
       "xdot_f_r_radps2",    "v_p_radps2",      "v_q_radps2",         "v_r_radps2",
       "u_ad_p_radps2",      "u_ad_q_radps2",   "u_ad_r_radps2",      "theta_hat_p_1ps",
       "theta_hat_q_1ps",    "theta_hat_r_1ps", "sigma_hat_p_radps2", "sigma_hat_q_radps2",
       "sigma_hat_r_radps2", "omega_hat_p",     "omega_hat_q",        "omega_hat_r"});
}

void CascadeController::write_telemetry(double* o) const {
  const MracStatus& ms = mrac_.status();
  detail::TelemetryWriter w(o);
  outer_.put_telemetry(w);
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
