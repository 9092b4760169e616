#include "rotorftc/control/allocation.hpp"

#include <algorithm>
#include <cmath>

#include "rotorftc/control/detail/require.hpp"

namespace rotorftc::control {

Allocator::Allocator(const AllocationParams& params, const model::VehicleParams& vehicle)
    : params_(params), mixer_((vehicle.validate(), vehicle)) {
  params_.validate();
  lo_ = mixer_.speed_min_rpm() * mixer_.speed_min_rpm();
  hi_ = mixer_.speed_max_rpm() * mixer_.speed_max_rpm();
  inv_yaw_budget_ = 1.0 / params_.yaw_error_budget_rad;
  thrust_per_share_ = 1.0 / mixer_.K_inv()(0, 0);  // 4 b: thrust of one rpm^2 on every rotor
}

void AllocationParams::validate() const {
  detail::require(yaw_error_budget_rad > 0 && yaw_error_budget_rad <= kPi,
                  "allocation.yaw_error_budget_rad", yaw_error_budget_rad,
                  "an angle in (0, pi] rad");
}

Vec4 Allocator::allocate(double thrust_N, const Vec3& moment_Nm, double yaw_error_rad) {
  // Eq. 9-10 bounds.
  const double mxy = mixer_.moment_xy_max_Nm(), mz = mixer_.moment_z_max_Nm();
  model::Wrench U;
  U[0] = std::clamp(thrust_N, 0.0, mixer_.thrust_max_N());
  U[1] = std::clamp(moment_Nm.x(), -mxy, mxy);
  U[2] = std::clamp(moment_Nm.y(), -mxy, mxy);
  U[3] = std::clamp(moment_Nm.z(), -mz, mz);
  status_.moment_limited = U[0] != thrust_N || U[1] != moment_Nm.x() || U[2] != moment_Nm.y() ||
                           U[3] != moment_Nm.z();
  status_.wrench_limited = U;

  const double lo = lo_, hi = hi_, span_max = hi - lo;
  const Mat4& Ki = mixer_.K_inv();
  // Omega^2 = c 1 + r + y (Eq. 8): c the thrust share per rotor, r roll/pitch, y yaw.
  Vec4 w2 = Ki * U;
  const double c0 = Ki(0, 0) * U[0];
  const Vec4 y = Ki.col(3) * U[3];
  bool shifted = false;
  status_.yaw_scale = 1.0;
  status_.thrust_shift_N = 0.0;
  if (params_.mode == AllocationMode::kClamp) {
    status_.thrust_available_N = std::max(hi - (w2.maxCoeff() - c0), 0.0) * thrust_per_share_;
  } else {
    Vec4 r = w2 - Vec4::Constant(c0) - y;
    // Yaw fraction that must be kept: all of it (kThrustLast), or more as the yaw error uses up
    // its budget (kYawLast).
    const double alpha_min =
        params_.mode == AllocationMode::kThrustLast
            ? 1.0
            : std::min(std::abs(yaw_error_rad) * inv_yaw_budget_, 1.0);
    double alpha = 0.0, alpha_fit = 0.0;  // alpha_fit: largest yaw fraction that fits at all
    const double span_r = r.maxCoeff() - r.minCoeff();
    if (span_r > span_max) {  // roll/pitch do not fit at any thrust: scale them, drop yaw
      r *= span_max / span_r;
      shifted = true;
    } else {
      // span(r + alpha y) <= span_max: only pairs with y_i > y_j tighten as alpha grows.
      alpha_fit = 1.0;
      for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) {
          const double dy = y[i] - y[j];
          const double room = span_max - (r[i] - r[j]);
          if (dy > room) alpha_fit = std::min(alpha_fit, room / dy);
        }
      // Yaw fraction that fits with the thrust shifted only as far as roll/pitch need.
      const double c_r = std::clamp(c0, lo - r.minCoeff(), hi - r.maxCoeff());
      double alpha_keep_thrust = 1.0;
      for (int i = 0; i < 4; ++i) {
        const double base = c_r + r[i];
        if (base + y[i] > hi) alpha_keep_thrust = std::min(alpha_keep_thrust, (hi - base) / y[i]);
        if (base + y[i] < lo) alpha_keep_thrust = std::min(alpha_keep_thrust, (lo - base) / y[i]);
      }
      alpha = std::clamp(std::min(std::max(alpha_keep_thrust, alpha_min), alpha_fit), 0.0, 1.0);
    }
    const Vec4 m = r + alpha * y;
    const double c = std::clamp(c0, lo - m.minCoeff(), hi - m.maxCoeff());
    shifted = shifted || c != c0;
    status_.yaw_scale = alpha;
    status_.thrust_shift_N = (c - c0) * thrust_per_share_;
    // Thrust the position loop may ask for: what fits with the yaw fraction that must be kept.
    const double keep = std::min(alpha_min, alpha_fit);
    status_.thrust_available_N = std::max(hi - (r + keep * y).maxCoeff(), 0.0) * thrust_per_share_;
    w2 = Vec4::Constant(c) + m;
  }
  bool clamped = shifted || status_.yaw_scale < 1.0;
  const Vec4 wc = w2.cwiseMax(lo).cwiseMin(hi);
  // Beyond rounding, a clamp here means the wrench did not fit.
  clamped = clamped || (wc - w2).cwiseAbs().maxCoeff() > 1e-9 * hi;
  const Vec4 cmd = wc.cwiseSqrt();
  status_.rotor_saturated = clamped;
  status_.rotor_at_max = wc.maxCoeff() >= hi * (1.0 - 1e-9);
  status_.rotor_cmd_rpm = cmd;
  status_.wrench_allocated = mixer_.K() * wc;  // Eq. 7
  return cmd;
}

}  // namespace rotorftc::control
