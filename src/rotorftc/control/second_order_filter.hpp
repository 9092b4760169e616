#pragma once
// Second-order low-pass filter C(s) = wn^2 / (s^2 + 2 zeta wn s + wn^2) (Eq. 17) on 3 channels,
// discretised exactly (zero-order hold on the input) at the controller step.
//
// State per channel: [y, ydot]. Continuous model
//     d/dt [y; ydot] = [0 1; -wn^2 -2 zeta wn] [y; ydot] + [0; wn^2] u,
// discrete model x(k+1) = Ad x(k) + Bd u(k) with [Ad Bd; 0 1] = expm([A B; 0 0] dt), computed once.
// ydot is read from the state: feeding the gyro rates in gives the filtered angular acceleration
// xdot_f of Eq. 19 with nothing differenced.
#include <Eigen/Core>

#include "rotorftc/control/params.hpp"
#include "rotorftc/math/types.hpp"
#include "rotorftc/param/schema.hpp"

namespace rotorftc::control {

class SecondOrderFilter {
 public:
  /// Validates and computes Ad, Bd for the step dt_s (s).
  SecondOrderFilter(const SecondOrderFilterParams& params, double dt_s);

  /// Sets the state (y, ydot) of all channels, e.g. y = current input, ydot = 0 for a steady start.
  void reset(const Vec3& y, const Vec3& ydot = Vec3::Zero()) {
    y_ = y;
    ydot_ = ydot;
  }

  /// One step with the input u(k) held over [k dt, (k+1) dt): afterwards y() and ydot() are the
  /// exact continuous response at (k+1) dt.
  void update(const Vec3& u) {
    const Vec3 y_next = ad_(0, 0) * y_ + ad_(0, 1) * ydot_ + bd_[0] * u;
    ydot_ = ad_(1, 0) * y_ + ad_(1, 1) * ydot_ + bd_[1] * u;
    y_ = y_next;
  }

  const Vec3& y() const { return y_; }
  const Vec3& ydot() const { return ydot_; }
  const Eigen::Matrix2d& Ad() const { return ad_; }
  const Eigen::Vector2d& Bd() const { return bd_; }
  const SecondOrderFilterParams& params() const { return params_; }
  double dt_s() const { return dt_s_; }

 private:
  SecondOrderFilterParams params_;
  double dt_s_;
  Eigen::Matrix2d ad_;
  Eigen::Vector2d bd_;
  Vec3 y_ = Vec3::Zero();
  Vec3 ydot_ = Vec3::Zero();
};

}  // namespace rotorftc::control
