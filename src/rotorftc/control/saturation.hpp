#pragma once
// Which moment axes allocation could not give in full, from the moment asked for and the moment
// allocated (B diag(e) Omega_cmd^2 in the allocator's model): the signal PX4's control allocator
// hands back to its rate controller for the integrator's anti-windup.
#include <array>
#include <cmath>

#include "rotorftc/math/types.hpp"

namespace rotorftc::control {

struct AxisSaturation {
  std::array<bool, 3> positive{};  // allocated less than asked: more in + would not come
  std::array<bool, 3> negative{};  // allocated more than asked (i.e. less negative)

  /// `tolerance_Nm` per axis absorbs rounding in the allocator's inverse.
  static AxisSaturation from(const Vec3& asked_Nm, const Vec3& allocated_Nm,
                             const Vec3& tolerance_Nm) {
    AxisSaturation s;
    for (int i = 0; i < 3; ++i) {
      s.positive[i] = allocated_Nm[i] < asked_Nm[i] - tolerance_Nm[i];
      s.negative[i] = allocated_Nm[i] > asked_Nm[i] + tolerance_Nm[i];
    }
    return s;
  }
  /// -1, 0 or +1 per axis (for the log).
  double sign(int i) const { return positive[i] ? 1.0 : (negative[i] ? -1.0 : 0.0); }
};

}  // namespace rotorftc::control
