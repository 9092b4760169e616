#include "rotorftc/control/allocation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/LU>
#include <Eigen/QR>

namespace rotorftc::control {

Allocator::Allocator(const AllocationParams& params, const model::Airframe& airframe)
    : params_((params.validate(), params)), airframe_(airframe), n_(airframe.n_rotors()) {
  lo_ = airframe_.speed_min_rpm().cwiseProduct(airframe_.speed_min_rpm());
  hi_ = airframe_.speed_max_rpm().cwiseProduct(airframe_.speed_max_rpm());
  inv_yaw_budget_ = 1.0 / params_.yaw_error_budget_rad;
  status_.rotor_cmd_rpm = RotorVector::Zero(n_);
  set_effectiveness(RotorVector::Ones(n_));
}

void Allocator::set_effectiveness(const RotorVector& e) {
  B_eff_ = airframe_.B();
  for (int i = 0; i < n_; ++i) B_eff_.col(i) *= e[i];
  if (n_ == 4) {
    // Eq. 8: the exact inverse when it exists (a lost rotor makes B singular: fall through).
    Eigen::Matrix4d inv;
    bool ok = false;
    Eigen::Matrix4d(B_eff_).computeInverseWithCheck(inv, ok, 1e-30);
    if (ok) {
      P_ = inv;
      return;
    }
  }
  // Minimum-norm solution: P = B^T (B B^T)^-1 when B has full row rank, else the pseudo-inverse.
  P_ = B_eff_.completeOrthogonalDecomposition().pseudoInverse();
}

void Allocator::thrust_interval(const RotorVector& m, double* c_lo, double* c_hi) const {
  double a = -std::numeric_limits<double>::infinity(), b = std::numeric_limits<double>::infinity();
  for (int i = 0; i < n_; ++i) {
    const double t = P_(i, 0);
    if (!(t > 0.0)) continue;  // a rotor that gives no thrust does not bound the thrust
    a = std::max(a, (lo_[i] - m[i]) / t);
    b = std::min(b, (hi_[i] - m[i]) / t);
  }
  *c_lo = a;
  *c_hi = b;
}

RotorVector Allocator::allocate(double thrust_N, const Vec3& moment_Nm, double yaw_error_rad) {
  // Eq. 9-10 bounds.
  const Vec3& mmax = airframe_.moment_max_Nm();
  Wrench U;
  U[0] = std::clamp(thrust_N, 0.0, airframe_.thrust_max_N());
  for (int a = 0; a < 3; ++a) U[a + 1] = std::clamp(moment_Nm[a], -mmax[a], mmax[a]);
  status_.moment_limited = U[0] != thrust_N || U[1] != moment_Nm.x() || U[2] != moment_Nm.y() ||
                           U[3] != moment_Nm.z();
  status_.wrench_limited = U;

  const double c0 = U[0];
  const RotorVector t = P_.col(0);
  RotorVector r = P_.col(1) * U[1] + P_.col(2) * U[2];
  const RotorVector y = P_.col(3) * U[3];
  RotorVector w2 = c0 * t + r + y;
  bool shifted = false;
  status_.yaw_scale = 1.0;
  status_.thrust_shift_N = 0.0;
  double c_lo = 0.0, c_hi = 0.0;
  if (params_.mode == AllocationMode::kClamp) {
    thrust_interval(r + y, &c_lo, &c_hi);
    status_.thrust_available_N = std::max(c_hi, 0.0);
  } else {
    // Yaw fraction that must be kept: all of it (kThrustLast), or more as the yaw error uses up
    // its budget (kYawLast).
    const double alpha_min = params_.mode == AllocationMode::kThrustLast
                                 ? 1.0
                                 : std::min(std::abs(yaw_error_rad) * inv_yaw_budget_, 1.0);
    double alpha = 0.0, alpha_fit = 0.0;  // alpha_fit: largest yaw fraction that fits at all
    // m fits at some thrust iff (lo_i - m_i) t_j <= (hi_j - m_j) t_i for every pair i, j.
    double k_fit = 1.0;  // largest scale of r that fits
    for (int i = 0; i < n_; ++i)
      for (int j = 0; j < n_; ++j) {
        if (i == j || !(t[i] > 0.0) || !(t[j] > 0.0)) continue;
        const double coef = r[j] * t[i] - r[i] * t[j];
        const double room = hi_[j] * t[i] - lo_[i] * t[j];
        if (coef > room) k_fit = std::min(k_fit, room / coef);
      }
    if (k_fit < 1.0) {  // roll/pitch do not fit at any thrust: scale them, drop yaw
      r *= std::max(k_fit, 0.0);
      shifted = true;
    } else {
      alpha_fit = 1.0;
      for (int i = 0; i < n_; ++i)
        for (int j = 0; j < n_; ++j) {
          if (i == j || !(t[i] > 0.0) || !(t[j] > 0.0)) continue;
          const double coef = y[j] * t[i] - y[i] * t[j];
          const double room = (hi_[j] - r[j]) * t[i] - (lo_[i] - r[i]) * t[j];
          if (coef > room) alpha_fit = std::min(alpha_fit, room / coef);
        }
      // Yaw fraction that fits with the thrust shifted only as far as roll/pitch need.
      thrust_interval(r, &c_lo, &c_hi);
      const double c_r = std::clamp(c0, c_lo, std::max(c_lo, c_hi));
      double alpha_keep_thrust = 1.0;
      for (int i = 0; i < n_; ++i) {
        const double base = c_r * t[i] + r[i];
        if (base + y[i] > hi_[i]) alpha_keep_thrust = std::min(alpha_keep_thrust, (hi_[i] - base) / y[i]);
        if (base + y[i] < lo_[i]) alpha_keep_thrust = std::min(alpha_keep_thrust, (lo_[i] - base) / y[i]);
      }
      alpha = std::clamp(std::min(std::max(alpha_keep_thrust, alpha_min), alpha_fit), 0.0, 1.0);
    }
    const RotorVector m = r + alpha * y;
    thrust_interval(m, &c_lo, &c_hi);
    const double c = std::clamp(c0, c_lo, std::max(c_lo, c_hi));
    shifted = shifted || c != c0;
    status_.yaw_scale = alpha;
    status_.thrust_shift_N = c - c0;
    // Thrust the position loop may ask for: what fits with the yaw fraction that must be kept.
    const double keep = std::min(alpha_min, alpha_fit);
    thrust_interval(r + keep * y, &c_lo, &c_hi);
    status_.thrust_available_N = std::max(c_hi, 0.0);
    w2 = c * t + m;
  }
  bool clamped = shifted || status_.yaw_scale < 1.0;
  const RotorVector wc = w2.cwiseMax(lo_).cwiseMin(hi_);
  // Beyond rounding, a clamp here means the wrench did not fit.
  clamped = clamped || ((wc - w2).cwiseAbs() - 1e-9 * hi_).maxCoeff() > 0.0;
  status_.rotor_cmd_rpm = wc.cwiseSqrt();
  status_.rotor_saturated = clamped;
  Wrench U_alloc = Wrench::Zero();  // Eq. 7, column by column (fixed-size products)
  for (int i = 0; i < n_; ++i) U_alloc.noalias() += B_eff_.col(i) * wc[i];
  status_.wrench_allocated = U_alloc;
  return status_.rotor_cmd_rpm;
}

}  // namespace rotorftc::control
