#pragma once
// Robust model reference adaptive control on top of INDI (Eq. 20-25, with the sign of Eq. 25
// corrected; docs/controller.md).
//
// x = [p, q, r] (rad/s), R the body-rate command from the attitude loop, A_m = -diag(a) Hurwitz,
// B_m = I, k_g = -A_m (unity DC gain), Q = diag(q), P = diag(q / (2 a)) solves
// A_m^T P + P A_m = -Q.
//   reference model  xm'   = A_m xm + k_g R                                          (Eq. 20)
//   predictor        xhat' = A_m xhat + omega_hat u_ad + theta_hat |x|_inf + sigma_hat (Eq. 22)
//   adaptive laws    theta_hat' = G_theta Proj(theta_hat, -P xtilde |x|_inf)           (Eq. 23)
//                    sigma_hat' = G_sigma Proj(sigma_hat, -P xtilde)
//                    omega_hat' = G_omega Proj(omega_hat, -xtilde^T P u_ad)
//   control          u_ad = (k_g R - theta_hat |x|_inf - sigma_hat) / omega_hat     (Eq. 25)
//   pseudo-control   v = A_m x + u_ad  (to INDI, which makes x' ~ v)
// with xtilde = xhat - x. Eq. 25 prints +sigma_hat; the estimate must be cancelled, hence minus.
//
// Discretisation at the controller step dt: the reference model and the predictor are linear in
// their own state with inputs held over the step, so they are stepped exactly (zero-order hold,
// e^{-a dt}); the adaptive laws are stepped with forward Euler, and the estimates are then
// clamped to their bound sets (the continuous projection guarantees the bounds; the clamp keeps
// them under a finite step too).
#include "rotorftc/control/params.hpp"
#include "rotorftc/math/types.hpp"
#include "rotorftc/param/schema.hpp"

namespace rotorftc::control {

struct MracStatus {
  Vec3 xm_radps = Vec3::Zero();      // reference model state
  Vec3 xhat_radps = Vec3::Zero();    // predictor state
  Vec3 xtilde_radps = Vec3::Zero();  // xhat - x
  Vec3 u_ad_radps2 = Vec3::Zero();   // adaptive control (Eq. 25)
  Vec3 v_radps2 = Vec3::Zero();      // pseudo-control for INDI
  Vec3 theta_hat_1ps = Vec3::Zero();
  Vec3 sigma_hat_radps2 = Vec3::Zero();
  Vec3 omega_hat = Vec3::Ones();  // per axis; scalar mode repeats the one value
};

class RobustMrac {
 public:
  RobustMrac(const MracParams& params, double dt_s);

  /// Reference model and predictor at x, estimates at their initial values.
  void reset(const Vec3& x_radps);

  /// One controller step. Returns the pseudo-control v (rad/s^2). Never throws.
  Vec3 update(const Vec3& x_radps, const Vec3& rate_cmd_radps);

  const MracStatus& status() const { return status_; }
  const MracParams& params() const { return params_; }
  /// A_m = -diag(a) as its diagonal, and P = diag(q / 2a).
  Vec3 am_diagonal() const { return -params_.reference_poles_radps; }
  const Vec3& p_diagonal() const { return p_; }

 private:
  MracParams params_;
  double dt_s_;
  Vec3 a_;    // poles (A_m = -diag(a)), k_g = diag(a)
  Vec3 phi_;  // e^{-a dt}
  Vec3 psi_;  // (1 - e^{-a dt}) / a: ZOH input gain
  Vec3 p_;    // P diagonal
  Vec3 xm_ = Vec3::Zero(), xhat_ = Vec3::Zero();
  Vec3 theta_ = Vec3::Zero(), sigma_ = Vec3::Zero(), omega_ = Vec3::Ones();
  MracStatus status_;
};

}  // namespace rotorftc::control
