#include "rotorftc/control/cascade_controller.hpp"

#include <cmath>
#include <limits>

#include "rotorftc/control/detail/require.hpp"

namespace rotorftc::control {
namespace {

bool finite(const Vec3& v) { return v.allFinite(); }

}  // namespace

void ControllerParams::validate() const {
  detail::require(rate_hz >= 10 && rate_hz <= 1e5, "rate_hz", rate_hz,
                  "a controller rate in [10, 1e5] Hz");
  detail::require(thrust_available_filter_s >= 0 && thrust_available_filter_s < 100,
                  "thrust_available_filter_s", thrust_available_filter_s,
                  "a time constant in [0, 100) s");
  position.validate();
  attitude.validate();
  indi.validate(dt_s());
  mrac.validate(dt_s());
  allocation.validate();
}

CascadeController::CascadeController(const model::VehicleParams& vehicle,
                                     const ControllerParams& params)
    : params_((params.validate(), params)),
      dt_s_(params.dt_s()),
      hover_rpm_((vehicle.validate(), vehicle.hover_speed_rpm())),
      position_(params.position, vehicle, params.dt_s()),
      attitude_(params.attitude),
      mrac_(params.mrac, params.dt_s()),
      indi_(params.indi, vehicle, params.dt_s()),
      allocator_(params.allocation, vehicle),
      last_cmd_rpm_(Vec4::Constant(vehicle.hover_speed_rpm())),
      thrust_available_N_(std::numeric_limits<double>::infinity()),
      thrust_filter_alpha_(1.0 - std::exp(-params.dt_s() /
                                          std::max(params.thrust_available_filter_s, 1e-9))) {
  ControllerInput in;
  reset(in);
}

void CascadeController::reset(const ControllerInput& in) {
  const Vec4 rotor = in.has_rotor_speed ? in.rotor_speed_rpm : Vec4::Constant(hover_rpm_);
  position_.reset();
  mrac_.reset(in.gyro_B_radps);
  indi_.reset(in.gyro_B_radps, rotor);
  last_cmd_rpm_ = rotor;
  thrust_available_N_ = std::numeric_limits<double>::infinity();
  status_ = ControllerStatus{};
  status_.t_s = in.t_s;
  status_.rotor_cmd_rpm = rotor;
}

Vec4 CascadeController::update(const ControllerInput& in, const TrajectoryPoint& ref) {
  status_.t_s = in.t_s;
  const bool ok = finite(in.p_W_m) && finite(in.v_W_mps) && finite(in.euler_rad) &&
                  finite(in.gyro_B_radps) && (!in.has_rotor_speed || in.rotor_speed_rpm.allFinite()) &&
                  finite(ref.p_W_m) && finite(ref.v_W_mps) && finite(ref.a_W_mps2) &&
                  std::isfinite(ref.yaw_rad) && std::isfinite(ref.yaw_rate_radps);
  status_.input_valid = ok;
  if (!ok) return last_cmd_rpm_;  // hold the last command, state untouched

  // Position loop (Eq. 26-27) and inversion of Eq. 1.
  const PositionSetpoint sp = position_.update(in.p_W_m, in.v_W_mps, ref, thrust_available_N_);
  // Attitude loop -> body-rate command R.
  const Vec3 R = attitude_.update(in.euler_rad, sp.euler_cmd_rad, sp.euler_rate_ff_radps);
  // Robust MRAC pseudo-control (Eq. 20-25), INDI (Eq. 18).
  const Vec3 v = mrac_.update(in.gyro_B_radps, R);
  const Vec3 M = indi_.update(in.gyro_B_radps, v, in.rotor_speed_rpm, in.has_rotor_speed);
  // Limits (Eq. 9-10), mixer (Eq. 8), speed limits.
  const bool avail_limited = position_.status().thrust_limited &&
                             position_.status().thrust_limit_N < position_.thrust_max_N();
  const double thrust_cmd = avail_limited ? position_.thrust_max_N() : sp.thrust_N;
  const Vec4 cmd = allocator_.allocate(thrust_cmd, M, attitude_.status().euler_error_rad[2]);
  const AllocationStatus& as = allocator_.status();
  indi_.commit(as.wrench_allocated.tail<3>(), cmd);
  last_cmd_rpm_ = cmd;
  if (params_.thrust_limit_from_allocation) {
    if (std::isfinite(thrust_available_N_))
      thrust_available_N_ += thrust_filter_alpha_ * (as.thrust_available_N - thrust_available_N_);
    else
      thrust_available_N_ = as.thrust_available_N;
  }

  const PositionStatus& ps = position_.status();
  const AttitudeStatus& ats = attitude_.status();
  const MracStatus& ms = mrac_.status();
  const IndiStatus& is = indi_.status();
  status_.p_ref_W_m = ref.p_W_m;
  status_.v_ref_W_mps = ref.v_W_mps;
  status_.a_ref_W_mps2 = ref.a_W_mps2;
  status_.position_error_m = ps.error_m;
  status_.position_integral_mps2 = ps.integral_mps2;
  status_.accel_cmd_mps2 = ps.accel_achievable_mps2;
  status_.euler_cmd_rad = sp.euler_cmd_rad;
  status_.euler_rate_cmd_radps = ats.euler_rate_cmd_radps;
  status_.rate_cmd_radps = R;
  status_.xm_radps = ms.xm_radps;
  status_.xhat_radps = ms.xhat_radps;
  status_.xdot_f_radps2 = is.xdot_f_radps2;
  status_.v_radps2 = v;
  status_.u_ad_radps2 = ms.u_ad_radps2;
  status_.theta_hat_1ps = ms.theta_hat_1ps;
  status_.sigma_hat_radps2 = ms.sigma_hat_radps2;
  status_.omega_hat = ms.omega_hat;
  status_.moment_indi_Nm = M;
  status_.thrust_cmd_N = as.wrench_limited[0];
  status_.moment_cmd_Nm = as.wrench_limited.tail<3>();
  status_.rotor_cmd_rpm = cmd;
  status_.tilt_limited = ps.tilt_limited;
  status_.thrust_limited = ps.thrust_limited;
  status_.moment_limited = as.moment_limited;
  status_.rotor_saturated = as.rotor_saturated;
  return cmd;
}

}  // namespace rotorftc::control
