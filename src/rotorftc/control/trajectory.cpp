#include "rotorftc/control/trajectory.hpp"

#include <algorithm>
#include <cmath>

#include "rotorftc/control/detail/require.hpp"
#include "rotorftc/math/rotation.hpp"

namespace rotorftc::control {
namespace {

// Quintic smoothstep s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5 and its first two derivatives.
struct Smoothstep {
  double s, ds, dds;
};
Smoothstep smoothstep(double tau) {
  if (tau <= 0.0) return {0.0, 0.0, 0.0};
  if (tau >= 1.0) return {1.0, 0.0, 0.0};
  const double t2 = tau * tau, t3 = t2 * tau;
  return {t3 * (10.0 - 15.0 * tau + 6.0 * t2), 30.0 * t2 * (1.0 - 2.0 * tau + t2),
          60.0 * tau * (1.0 - 3.0 * tau + 2.0 * t2)};
}

// Phase of a rate that ramps with the smoothstep from 0 to 1 over T and holds 1 after:
// returns [integral, value, derivative] of the normalised rate at time t >= 0.
struct RampedPhase {
  double phase_s, rate, rate_dot_1ps;
};
RampedPhase ramped_phase(double t, double T) {
  if (t <= 0.0) return {0.0, 0.0, 0.0};
  if (T <= 0.0) return {t, 1.0, 0.0};
  if (t >= T) return {0.5 * T + (t - T), 1.0, 0.0};
  const double tau = t / T, t2 = tau * tau;
  // Integral of s over [0, tau] is 2.5 tau^4 - 3 tau^5 + tau^6.
  const double integral = T * t2 * t2 * (2.5 - 3.0 * tau + t2);
  const Smoothstep s = smoothstep(tau);
  return {integral, s.s, s.ds / T};
}

}  // namespace

HelixTrajectory::HelixTrajectory(const HelixParams& params) : params_(params) {
  params_.validate();
  yaw_wrapped_rad_ = math::wrap_pi(params_.yaw_rad);
}

Vec3 HelixTrajectory::start_point_W_m() const {
  const HelixParams& P = params_;
  return P.centre_W_m +
         P.radius_m * Vec3(std::cos(P.start_angle_rad), std::sin(P.start_angle_rad), 0.0);
}

TrajectoryPoint HelixTrajectory::evaluate(double t_s) const {
  const HelixParams& P = params_;
  const RampedPhase ph = ramped_phase(t_s - P.t_start_s, P.ramp_s);
  const double w = P.angular_rate_radps;
  const double angle = P.start_angle_rad + w * ph.phase_s;
  const double rate = w * ph.rate, rate_dot = w * ph.rate_dot_1ps;
  const double c = std::cos(angle), s = std::sin(angle), r = P.radius_m;
  TrajectoryPoint out;
  out.p_W_m = P.centre_W_m + Vec3(r * c, r * s, -P.climb_rate_mps * ph.phase_s);
  out.v_W_mps = Vec3(-r * s * rate, r * c * rate, -P.climb_rate_mps * ph.rate);
  out.a_W_mps2 = Vec3(-r * (c * rate * rate + s * rate_dot), r * (-s * rate * rate + c * rate_dot),
                      -P.climb_rate_mps * ph.rate_dot_1ps);
  if (P.yaw_mode == YawMode::kTangent) {
    // Direction of travel of angle -> [cos, sin]: angle + pi/2 for w > 0, angle - pi/2 for w < 0.
    const double side = w >= 0.0 ? 0.5 * kPi : -0.5 * kPi;
    const double yaw = angle + side + P.yaw_rad;
    out.yaw_rad = (yaw > kPi || yaw <= -kPi) ? math::wrap_pi(yaw) : yaw;
    out.yaw_rate_radps = rate;
  } else {
    out.yaw_rad = yaw_wrapped_rad_;
    out.yaw_rate_radps = 0.0;
  }
  return out;
}

HoverTrajectory::HoverTrajectory(const HoverParams& params) {
  params.validate();
  point_.p_W_m = params.p_W_m;
  point_.yaw_rad = math::wrap_pi(params.yaw_rad);
}

TrajectoryPoint HoverTrajectory::evaluate(double /*t_s*/) const { return point_; }

void WaypointParams::validate() const {
  param::check_fields(*this);
  if (waypoints.empty()) param::fail("points", "[]", "at least one waypoint");
}

WaypointTrajectory::WaypointTrajectory(const WaypointParams& params)
    : waypoints_(params.waypoints), t_start_s_(params.t_start_s) {
  params.validate();
  constexpr double kPeakOfSmoothstepSlope = 1.875;  // max of s'(tau) = 30 tau^2 (1 - tau)^2
  double t = t_start_s_;
  for (std::size_t i = 0; i + 1 < waypoints_.size(); ++i) {
    const double d = (waypoints_[i + 1].p_W_m - waypoints_[i].p_W_m).norm();
    const double dpsi = math::wrap_pi(waypoints_[i + 1].yaw_rad - waypoints_[i].yaw_rad);
    const double T = std::max({kPeakOfSmoothstepSlope * d / params.cruise_speed_mps,
                               kPeakOfSmoothstepSlope * std::abs(dpsi) / params.yaw_rate_max_radps,
                               params.min_segment_s});
    t += T;
    segment_end_s_.push_back(t);
    yaw_delta_rad_.push_back(dpsi);
  }
}

TrajectoryPoint WaypointTrajectory::evaluate(double t_s) const {
  TrajectoryPoint out;
  if (segment_end_s_.empty() || t_s <= t_start_s_) {
    out.p_W_m = waypoints_.front().p_W_m;
    out.yaw_rad = math::wrap_pi(waypoints_.front().yaw_rad);
    return out;
  }
  if (t_s >= segment_end_s_.back()) {
    out.p_W_m = waypoints_.back().p_W_m;
    out.yaw_rad = math::wrap_pi(waypoints_.back().yaw_rad);
    return out;
  }
  const auto it = std::upper_bound(segment_end_s_.begin(), segment_end_s_.end(), t_s);
  const std::size_t i = static_cast<std::size_t>(it - segment_end_s_.begin());
  const double t0 = i == 0 ? t_start_s_ : segment_end_s_[i - 1];
  const double T = segment_end_s_[i] - t0;
  const Smoothstep s = smoothstep((t_s - t0) / T);
  const Vec3 d = waypoints_[i + 1].p_W_m - waypoints_[i].p_W_m;
  out.p_W_m = waypoints_[i].p_W_m + s.s * d;
  out.v_W_mps = (s.ds / T) * d;
  out.a_W_mps2 = (s.dds / (T * T)) * d;
  out.yaw_rad = math::wrap_pi(waypoints_[i].yaw_rad + s.s * yaw_delta_rad_[i]);
  out.yaw_rate_radps = (s.ds / T) * yaw_delta_rad_[i];
  return out;
}

}  // namespace rotorftc::control
