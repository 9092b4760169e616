#include "rotorftc/control/mrac.hpp"

#include <algorithm>
#include <cmath>

#include "rotorftc/control/detail/require.hpp"
#include "rotorftc/control/projection.hpp"

namespace rotorftc::control {
namespace {

// Clamp a vector into the ball |v| <= r.
Vec3 clamp_ball(const Vec3& v, double r) {
  const double n = v.norm();
  return n > r ? Vec3(v * (r / n)) : v;
}

}  // namespace

void MracParams::validate(double dt_s) const {
  detail::require(dt_s > 0 && dt_s < 1.0, "dt_s", dt_s, "a controller step in (0, 1) s");
  param::check_fields(*this);
  detail::require_each(
      reference_poles_radps, [dt_s](double a) { return a * dt_s < 1.0; }, "reference_poles_radps",
      "poles a with a dt < 1 at the controller step");
  detail::require(omega_max > omega_min, "omega_max", omega_max, "omega_U above omega_min");
  detail::require(omega_init >= omega_min && omega_init <= omega_max, "omega_init", omega_init,
                  "a value in [omega_min, omega_max]");
}

RobustMrac::RobustMrac(const MracParams& params, double dt_s) : params_(params), dt_s_(dt_s) {
  params_.validate(dt_s);
  a_ = params_.reference_poles_radps;
  for (int i = 0; i < 3; ++i) {
    phi_[i] = std::exp(-a_[i] * dt_s);
    psi_[i] = (1.0 - phi_[i]) / a_[i];
    p_[i] = params_.lyapunov_q[i] / (2.0 * a_[i]);  // A_m^T P + P A_m = -Q, diagonal
  }
  reset(Vec3::Zero());
}

void RobustMrac::reset(const Vec3& x_radps) {
  xm_ = x_radps;
  xhat_ = x_radps;
  theta_.setZero();
  sigma_.setZero();
  omega_.setConstant(params_.enabled ? params_.omega_init : 1.0);
  status_ = MracStatus{};
  status_.xm_radps = xm_;
  status_.xhat_radps = xhat_;
  status_.omega_hat = omega_;
}

Vec3 RobustMrac::update(const Vec3& x, const Vec3& R) {
  const double x_inf = x.cwiseAbs().maxCoeff();
  const Vec3 xtilde = xhat_ - x;
  const Vec3 kgR = a_.cwiseProduct(R);  // k_g R with k_g = -A_m
  // Eq. 25 (sign corrected); disabled: theta = sigma = 0, omega = 1.
  const Vec3 u_ad = (kgR - theta_ * x_inf - sigma_).cwiseQuotient(omega_);
  const Vec3 v = -a_.cwiseProduct(x) + u_ad;  // v = A_m x + u_ad

  status_.xm_radps = xm_;
  status_.xhat_radps = xhat_;
  status_.xtilde_radps = xtilde;
  status_.u_ad_radps2 = u_ad;
  status_.v_radps2 = v;

  // Eq. 20 and Eq. 22, exact for the linear part with inputs held over the step.
  xm_ = phi_.cwiseProduct(xm_) + (Vec3::Ones() - phi_).cwiseProduct(R);
  const Vec3 f = omega_.cwiseProduct(u_ad) + theta_ * x_inf + sigma_;
  xhat_ = phi_.cwiseProduct(xhat_) + psi_.cwiseProduct(f);

  if (params_.enabled) {
    // Eq. 23 with Eq. 24, forward Euler, then clamp into the bound sets.
    const MracParams& P = params_;
    const double eps = P.projection_tolerance;
    const Vec3 pxt = p_.cwiseProduct(xtilde);
    theta_ +=
        dt_s_ * P.gamma_theta * projection<3>(theta_, Vec3(-pxt * x_inf), P.theta_max_1ps, eps);
    theta_ = clamp_ball(theta_, P.theta_max_1ps);
    sigma_ += dt_s_ * P.gamma_sigma * projection<3>(sigma_, Vec3(-pxt), P.sigma_max_radps2, eps);
    sigma_ = clamp_ball(sigma_, P.sigma_max_radps2);
    if (P.omega_mode == OmegaMode::kScalar) {
      const double y = -pxt.dot(u_ad);
      double w = omega_[0] + dt_s_ * P.gamma_omega *
                                 projection_interval(omega_[0], y, P.omega_min, P.omega_max, eps);
      w = std::clamp(w, P.omega_min, P.omega_max);
      omega_.setConstant(w);
    } else {
      for (int i = 0; i < 3; ++i) {
        const double y = -pxt[i] * u_ad[i];
        const double w =
            omega_[i] + dt_s_ * P.gamma_omega *
                            projection_interval(omega_[i], y, P.omega_min, P.omega_max, eps);
        omega_[i] = std::clamp(w, P.omega_min, P.omega_max);
      }
    }
  }
  status_.theta_hat_1ps = theta_;
  status_.sigma_hat_radps2 = sigma_;
  status_.omega_hat = omega_;
  return v;
}

}  // namespace rotorftc::control
