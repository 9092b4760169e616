#pragma once
// Whole control steps of a latency: the one rounding the actuator stage and the controllers that
// compensate it share.
#include <cmath>

namespace rotorftc::math {

/// The control steps after which something `delay_s` late is served at period `period_s`: the
/// first step at or after the delay (rounded up; a delay within 1e-6 of a step is that step).
inline int steps_at_or_after(double delay_s, double period_s) {
  return static_cast<int>(std::ceil(delay_s / period_s - 1e-6));
}

}  // namespace rotorftc::math
