#pragma once
// A test airframe: the S500's coefficients with n rotors evenly on a circle, alternating spins
// (rotor i at azimuth 360 (i + phase) / n degrees from the nose, clockwise seen from above).
#include <cmath>

#include "rotorftc/model/vehicle_params.hpp"

namespace rotorftc::testing {

inline model::VehicleParams ring_vehicle(int n, double radius_m = 0.25, double phase = 0.5,
                                         bool reaction_torque = false) {
  model::VehicleParams p;
  p.rotors.assign(static_cast<std::size_t>(n), model::RotorSpec{});
  for (int i = 0; i < n; ++i) {
    const double az = 2.0 * kPi * (i + phase) / n;
    p.rotors[i].position_m = Vec3(radius_m * std::cos(az), radius_m * std::sin(az), 0.0);
    p.rotors[i].spin = i % 2 == 0 ? model::Spin::kCcw : model::Spin::kCw;
  }
  p.rotor_reaction_torque = reaction_torque;
  return p;
}

}  // namespace rotorftc::testing
