#pragma once
// One interface for control allocation: the wrench [T, Mx, My, Mz] (body FRD, T along -z_B) the
// controller wants -> rotor speed commands, for the effectiveness model of model::Airframe (its
// B, per rotor). Two implementations:
//  - control::Allocator (allocation.hpp): PX4's sequential desaturation (pseudo-inverse, then
//    thrust and yaw as the desaturation directions), used by indi_mrac, indi, ndi and pid;
//  - control::ftc::WlsAllocator (ftc/wls_allocator.hpp): weighted least squares with box
//    constraints (active set), used by ftc_indi.
// A failed rotor is a zeroed column: set_effectiveness with e_i = 0. Every call is
// allocation-free and never throws, except set_limits on limits that are not 0 <= min < max.
#include "rotorftc/math/types.hpp"

namespace rotorftc::control {

class ControlAllocator {
 public:
  virtual ~ControlAllocator() = default;
  /// The effectiveness each rotor is taken to have (1 healthy, 0 lost), scaling its column of B.
  virtual void set_effectiveness(const RotorVector& effectiveness) = 0;
  /// Rotor speed limits (rpm, one per rotor). Throws std::invalid_argument on bad limits.
  virtual void set_limits(const RotorVector& min_rpm, const RotorVector& max_rpm) = 0;
  /// Wrench (N, N m) -> rotor speed commands (rpm), within the limits.
  virtual const RotorVector& allocate(const Wrench& wrench) = 0;
  /// B diag(e) Omega_cmd^2 of the last allocate(): the wrench the model says the commands give.
  virtual Wrench allocated_wrench() const = 0;
  virtual int n_rotors() const = 0;
};

}  // namespace rotorftc::control
