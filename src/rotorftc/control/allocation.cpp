#include "rotorftc/control/allocation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/LU>
#include <Eigen/QR>

namespace rotorftc::control {

Allocator::Allocator(const AllocationParams& params, const model::Airframe& airframe)
    : params_((params.validate(), params)), airframe_(airframe), n_(airframe.n_rotors()) {
  set_bounds();
  inv_yaw_budget_ = 1.0 / params_.yaw_error_budget_rad;
  status_.rotor_cmd_rpm = RotorVector::Zero(n_);
  set_effectiveness(RotorVector::Ones(n_));
}

void Allocator::set_bounds() {
  for (int i = 0; i < n_; ++i) {
    lo_[i] = airframe_.speed_min_rpm()[i] * airframe_.speed_min_rpm()[i];
    hi_[i] = airframe_.speed_max_rpm()[i] * airframe_.speed_max_rpm()[i];
  }
}

void Allocator::set_limits(const RotorVector& min_rpm, const RotorVector& max_rpm) {
  airframe_.set_speed_limits(min_rpm, max_rpm);
  set_bounds();
  set_effectiveness(e_);  // P is unchanged, but keep one path
}

void Allocator::set_effectiveness(const RotorVector& e) {
  e_ = e;
  B_eff_ = airframe_.B();
  for (int i = 0; i < n_; ++i) B_eff_.col(i) *= e[i];
  bool done = false;
  if (n_ == 4) {
    // Eq. 8: the exact inverse when it exists (a lost rotor makes B singular: fall through).
    Eigen::Matrix4d inv;
    Eigen::Matrix4d(B_eff_).computeInverseWithCheck(inv, done, 1e-30);
    if (done) P_ = inv;
  }
  // Minimum-norm solution: P = B^T (B B^T)^-1 when B has full row rank, else the pseudo-inverse.
  if (!done) P_ = B_eff_.completeOrthogonalDecomposition().pseudoInverse();
  for (int i = 0; i < n_; ++i) {
    t_[i] = P_(i, 0);
    inv_t_[i] = t_[i] > 0.0 ? 1.0 / t_[i] : 0.0;
    pr_[i] = P_(i, 1);
    pp_[i] = P_(i, 2);
    py_[i] = P_(i, 3);
  }
}

template <int N>
void Allocator::thrust_interval(const Row& m, double* c_lo, double* c_hi) const {
  const int n = N > 0 ? N : n_;
  double a = -std::numeric_limits<double>::infinity(), b = std::numeric_limits<double>::infinity();
  for (int i = 0; i < n; ++i) {
    if (inv_t_[i] == 0.0) continue;  // a rotor that gives no thrust does not bound the thrust
    a = std::max(a, (lo_[i] - m[i]) * inv_t_[i]);
    b = std::min(b, (hi_[i] - m[i]) * inv_t_[i]);
  }
  *c_lo = a;
  *c_hi = b;
}

const RotorVector& Allocator::allocate_ref(double thrust_N, const Vec3& moment_Nm,
                                           double yaw_error_rad) {
  switch (n_) {  // the common rotor counts with their loops unrolled
    case 4:
      return allocate_n<4>(thrust_N, moment_Nm, yaw_error_rad);
    case 6:
      return allocate_n<6>(thrust_N, moment_Nm, yaw_error_rad);
    case 8:
      return allocate_n<8>(thrust_N, moment_Nm, yaw_error_rad);
    default:
      return allocate_n<0>(thrust_N, moment_Nm, yaw_error_rad);
  }
}

template <int N>
const RotorVector& Allocator::allocate_n(double thrust_N, const Vec3& moment_Nm,
                                         double yaw_error_rad) {
  // Eq. 9-10 bounds.
  const Vec3& mmax = airframe_.moment_max_Nm();
  Wrench U;
  U[0] = std::clamp(thrust_N, 0.0, airframe_.thrust_max_N());
  for (int a = 0; a < 3; ++a) U[a + 1] = std::clamp(moment_Nm[a], -mmax[a], mmax[a]);
  status_.moment_limited =
      U[0] != thrust_N || U[1] != moment_Nm.x() || U[2] != moment_Nm.y() || U[3] != moment_Nm.z();
  status_.wrench_limited = U;

  const int n = N > 0 ? N : n_;
  const double c0 = U[0];
  Row r{}, y{}, m{};
  for (int i = 0; i < n; ++i) {
    r[i] = pr_[i] * U[1] + pp_[i] * U[2];
    y[i] = py_[i] * U[3];
    m[i] = r[i] + y[i];
  }
  bool shifted = false;
  status_.yaw_scale = 1.0;
  status_.thrust_shift_N = 0.0;
  double c_lo = 0.0, c_hi = 0.0;
  double c = c0;
  if (params_.mode == AllocationMode::kClamp) {
    thrust_interval<N>(m, &c_lo, &c_hi);
    status_.thrust_available_N = std::max(c_hi, 0.0);
  } else {
    // Yaw fraction that must be kept: all of it (kThrustLast), or more as the yaw error uses up
    // its budget (kYawLast).
    const double alpha_min = params_.mode == AllocationMode::kThrustLast
                                 ? 1.0
                                 : std::min(std::abs(yaw_error_rad) * inv_yaw_budget_, 1.0);
    double alpha = 0.0, alpha_fit = 0.0;  // alpha_fit: largest yaw fraction that fits at all
    // v fits at some thrust iff (lo_i - v_i) t_j <= (hi_j - v_j) t_i for every pair i, j, that
    // is iff its thrust interval is not empty; the pairs are only searched when it is.
    thrust_interval<N>(r, &c_lo, &c_hi);
    if (c_lo > c_hi) {  // roll/pitch do not fit at any thrust: scale them, drop yaw
      double k_fit = 1.0;
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          if (i == j || inv_t_[i] == 0.0 || inv_t_[j] == 0.0) continue;
          const double coef = r[j] * t_[i] - r[i] * t_[j];
          const double room = hi_[j] * t_[i] - lo_[i] * t_[j];
          if (coef > room) k_fit = std::min(k_fit, room / coef);
        }
      for (int i = 0; i < n; ++i) r[i] *= std::max(k_fit, 0.0);
      thrust_interval<N>(r, &c_lo, &c_hi);
      shifted = true;
    } else {
      // Yaw fraction that fits with the thrust shifted only as far as roll/pitch need.
      const double c_r = std::clamp(c0, c_lo, c_hi);
      double alpha_keep_thrust = 1.0;
      for (int i = 0; i < n; ++i) {
        const double base = c_r * t_[i] + r[i];
        if (base + y[i] > hi_[i])
          alpha_keep_thrust = std::min(alpha_keep_thrust, (hi_[i] - base) / y[i]);
        if (base + y[i] < lo_[i])
          alpha_keep_thrust = std::min(alpha_keep_thrust, (lo_[i] - base) / y[i]);
      }
      alpha_fit = 1.0;  // all of yaw fits at c_r when alpha_keep_thrust is 1; else search
      double m_lo = 0.0, m_hi = 0.0;
      if (alpha_keep_thrust < 1.0) thrust_interval<N>(m, &m_lo, &m_hi);
      if (alpha_keep_thrust < 1.0 && m_lo > m_hi) {
        for (int i = 0; i < n; ++i)
          for (int j = 0; j < n; ++j) {
            if (i == j || inv_t_[i] == 0.0 || inv_t_[j] == 0.0) continue;
            const double coef = y[j] * t_[i] - y[i] * t_[j];
            const double room = (hi_[j] - r[j]) * t_[i] - (lo_[i] - r[i]) * t_[j];
            if (coef > room) alpha_fit = std::min(alpha_fit, room / coef);
          }
      }
      alpha = std::clamp(std::min(std::max(alpha_keep_thrust, alpha_min), alpha_fit), 0.0, 1.0);
    }
    // Thrust the position loop may ask for: what fits with the yaw fraction that must be kept.
    const double keep = std::min(alpha_min, alpha_fit);
    for (int i = 0; i < n; ++i) m[i] = r[i] + alpha * y[i];
    thrust_interval<N>(m, &c_lo, &c_hi);
    c = std::clamp(c0, c_lo, std::max(c_lo, c_hi));
    shifted = shifted || c != c0;
    status_.yaw_scale = alpha;
    status_.thrust_shift_N = c - c0;
    double k_hi = c_hi;
    if (keep != alpha) {
      Row mk{};
      for (int i = 0; i < n; ++i) mk[i] = r[i] + keep * y[i];
      double k_lo = 0.0;
      thrust_interval<N>(mk, &k_lo, &k_hi);
    }
    status_.thrust_available_N = std::max(k_hi, 0.0);
  }
  bool clamped = shifted || status_.yaw_scale < 1.0;
  RotorVector& cmd = status_.rotor_cmd_rpm;
  if constexpr (N > 0) {
    // Fixed-size vector operations for the common rotor counts (SIMD square roots, product).
    using V = Eigen::Matrix<double, N, 1>;
    const Eigen::Map<const V> tv(t_.data()), mv(m.data()), lov(lo_.data()), hiv(hi_.data());
    const V w = c * tv + mv;
    const V wc = w.cwiseMax(lov).cwiseMin(hiv);
    // Beyond rounding, a clamp here means the wrench did not fit.
    clamped = clamped || ((wc - w).cwiseAbs() - 1e-9 * hiv).maxCoeff() > 0.0;
    cmd = wc.cwiseSqrt();
    status_.wrench_allocated.noalias() = B_eff_.template leftCols<N>() * wc;  // Eq. 7
  } else {
    Wrench U_alloc = Wrench::Zero();  // Eq. 7, column by column
    for (int i = 0; i < n; ++i) {
      const double w = c * t_[i] + m[i];
      const double wc = std::min(std::max(w, lo_[i]), hi_[i]);
      clamped = clamped || std::abs(wc - w) > 1e-9 * hi_[i];
      cmd[i] = std::sqrt(wc);
      U_alloc.noalias() += B_eff_.col(i) * wc;
    }
    status_.wrench_allocated = U_alloc;
  }
  status_.rotor_saturated = clamped;
  return cmd;
}

}  // namespace rotorftc::control
