#pragma once
// The allocation -> position loop feedback of the cascade (CascadeParams::
// thrust_limit_from_allocation), shared by the baseline controllers (ndi, pid) so that their
// outer loops behave as the cascade's: the thrust that fitted with the last moments, low-passed
// over `filter_s`, is the position loop's thrust limit at the next step; while the position loop
// sits at that limit allocation is asked for the Eq. 9 maximum and shifts it down to what fits.
#include <algorithm>
#include <cmath>
#include <limits>

#include "rotorftc/control/position_pid.hpp"

namespace rotorftc::control {

class AvailableThrust {
 public:
  AvailableThrust(bool enabled, double filter_s, double dt_s)
      : enabled_(enabled), alpha_(1.0 - std::exp(-dt_s / std::max(filter_s, 1e-9))) {}

  void reset() { value_N_ = std::numeric_limits<double>::infinity(); }
  /// The position loop's thrust limit for this step (+inf: none yet, or the feedback is off).
  double limit_N() const { return value_N_; }

  /// The thrust to ask allocation for: the Eq. 9 maximum while the position loop is held at the
  /// available thrust, else its own setpoint.
  static double thrust_command_N(const PositionPid& position, double setpoint_N) {
    const PositionStatus& ps = position.status();
    const bool avail_limited = ps.thrust_limited && ps.thrust_limit_N < position.thrust_max_N();
    return avail_limited ? position.thrust_max_N() : setpoint_N;
  }

  /// After allocation: the thrust that fitted with the moments.
  void update(double thrust_available_N) {
    if (!enabled_) return;
    if (std::isfinite(value_N_))
      value_N_ += alpha_ * (thrust_available_N - value_N_);
    else
      value_N_ = thrust_available_N;
  }

 private:
  bool enabled_;
  double alpha_;
  double value_N_ = std::numeric_limits<double>::infinity();
};

}  // namespace rotorftc::control
