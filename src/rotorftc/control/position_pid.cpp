#include "rotorftc/control/position_pid.hpp"

#include <algorithm>
#include <cmath>

#include "rotorftc/control/detail/require.hpp"
#include "rotorftc/model/airframe.hpp"

namespace rotorftc::control {

ThrustAttitude invert_thrust_attitude(const Vec3& a, double spsi, double cpsi, double m, double g) {
  // Specific thrust vector (T/m) b3 = g e_z - a (NED, b3 the body z axis).
  const Vec3 f(-a.x(), -a.y(), g - a.z());
  const double fn = f.norm();
  ThrustAttitude out;
  out.thrust_N = m * fn;
  if (fn <= 0.0) return out;
  const double A = f.x() / fn, B = f.y() / fn, C = f.z() / fn;
  out.roll_rad = std::asin(std::clamp(A * spsi - B * cpsi, -1.0, 1.0));
  out.pitch_rad = std::atan2(A * cpsi + B * spsi, C);
  return out;
}

PositionPid::PositionPid(const PositionPidParams& params, const model::VehicleParams& vehicle,
                         double dt_s)
    : params_(params), dt_s_(dt_s) {
  params_.validate();
  vehicle.validate();
  detail::require(dt_s > 0 && dt_s < 1.0, "dt_s", dt_s, "a controller step in (0, 1) s");
  mass_kg_ = vehicle.mass_kg;
  g_ = vehicle.gravity_mps2;
  thrust_max_N_ = params_.thrust_max_fraction * model::Airframe(vehicle).thrust_max_N();
  detail::require(params_.thrust_min_N < thrust_max_N_, "thrust_min_N", params_.thrust_min_N,
                  "a thrust below the maximum thrust (Eq. 9)");
  drag_per_mass_ = vehicle.drag_translational_Nspm / vehicle.mass_kg;
  tan_tilt_max_ = std::tan(params_.tilt_max_rad);
}

void PositionPid::reset(const Vec3& integral_mps2) {
  integral_ = integral_mps2;
  status_ = PositionStatus{};
  status_.integral_mps2 = integral_;
}

PositionSetpoint PositionPid::update(const Vec3& p, const Vec3& v, const TrajectoryPoint& ref,
                                     double thrust_available_N) {
  const PositionPidParams& P = params_;
  const Vec3 e = ref.p_W_m - p;
  const Vec3 ev = P.velocity_feedforward ? Vec3(ref.v_W_mps - v) : Vec3(-v);
  // Eq. 27 with the derivative on the measurement.
  Vec3 a_d = ref.a_W_mps2 + P.kp_1ps2.cwiseProduct(e) + integral_ + P.kd_1ps.cwiseProduct(ev);
  if (P.drag_feedforward) a_d += drag_per_mass_.cwiseProduct(v);

  // Specific thrust vector f = g e_z - a_d, limited: vertical part, tilt, then magnitude
  // (Eq. 9) with the vertical part kept first.
  Vec3 f(-a_d.x(), -a_d.y(), g_ - a_d.z());
  bool tilt_limited = false, thrust_limited = false;
  if (f.z() < P.min_vertical_accel_mps2) {
    f.z() = P.min_vertical_accel_mps2;
    thrust_limited = true;
  }
  const double fh = std::sqrt(f.x() * f.x() + f.y() * f.y());
  const double fh_tilt = f.z() * tan_tilt_max_;
  if (fh > fh_tilt) {
    const double k = fh_tilt / fh;
    f.x() *= k;
    f.y() *= k;
    tilt_limited = true;
  }
  const double thrust_limit = std::clamp(thrust_available_N, P.thrust_min_N, thrust_max_N_);
  const double f_max = thrust_limit / mass_kg_, f_min = P.thrust_min_N / mass_kg_;
  const double fn2 = f.squaredNorm();
  if (fn2 > f_max * f_max) {
    thrust_limited = true;
    // Priority: horizontal up to horizontal_priority_accel, then vertical, then the rest.
    const double h = std::sqrt(f.x() * f.x() + f.y() * f.y());
    const double h_prio = std::min({h, P.horizontal_priority_accel_mps2, f_max});
    const double z = std::min(f.z(), std::sqrt(f_max * f_max - h_prio * h_prio));
    const double h_new = std::sqrt(std::max(f_max * f_max - z * z, 0.0));
    if (h > 0.0) {
      const double k = std::min(h_new, h) / h;
      f.x() *= k;
      f.y() *= k;
    }
    f.z() = z;
  } else if (fn2 < f_min * f_min) {
    thrust_limited = true;
    f *= f_min / std::sqrt(fn2);
  }
  const Vec3 a_ach(-f.x(), -f.y(), g_ - f.z());

  // Integral with anti-windup (Fig. 5), then the integrator limit.
  const Vec3 excess = a_ach - a_d;  // zero unless a limit is active
  Vec3 di = P.ki_1ps3.cwiseProduct(e);
  switch (P.anti_windup) {
    case AntiWindup::kNone:
      break;
    case AntiWindup::kBackCalculation:
      di += P.back_calculation_gain_1ps * excess;
      break;
    case AntiWindup::kConditional:
      for (int i = 0; i < 3; ++i)
        if (excess[i] != 0.0 && di[i] * excess[i] < 0.0) di[i] = 0.0;
      break;
  }
  integral_ += dt_s_ * di;
  integral_ = integral_.cwiseMax(-P.integral_limit_mps2).cwiseMin(P.integral_limit_mps2);

  if (ref.yaw_rad != yaw_cached_rad_) {  // constant heading: no trig per step
    yaw_cached_rad_ = ref.yaw_rad;
    sin_yaw_ = std::sin(ref.yaw_rad);
    cos_yaw_ = std::cos(ref.yaw_rad);
  }
  const ThrustAttitude ta = invert_thrust_attitude(a_ach, sin_yaw_, cos_yaw_, mass_kg_, g_);

  status_.error_m = e;
  status_.integral_mps2 = integral_;
  status_.accel_desired_mps2 = a_d;
  status_.accel_achievable_mps2 = a_ach;
  status_.thrust_limit_N = thrust_limit;
  status_.tilt_limited = tilt_limited;
  status_.thrust_limited = thrust_limited;

  PositionSetpoint out;
  out.thrust_N = ta.thrust_N;
  out.euler_cmd_rad = Vec3(ta.roll_rad, ta.pitch_rad, ref.yaw_rad);
  out.euler_rate_ff_radps = Vec3(0.0, 0.0, ref.yaw_rate_radps);
  return out;
}

}  // namespace rotorftc::control
