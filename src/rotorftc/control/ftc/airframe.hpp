#pragma once
// The fault-tolerant controller's model of the vehicle: the rotors of a model::Airframe (B,
// limits, spins) plus the rigid-body and rotor terms ftc_indi inverts (mass, inertia, J_T, motor
// bandwidth, rotational drag). B (4 x n) maps the squared rotor speeds Omega_i^2 (rpm^2) to the
// wrench [T, Mx, My, Mz] (body FRD, T along -z_B) for healthy rotors; the controller multiplies
// column i by its estimated effectiveness.
#include "rotorftc/math/types.hpp"
#include "rotorftc/model/vehicle_params.hpp"

namespace rotorftc::control::ftc {

struct FtcAirframe {
  int n_rotors = 0;
  EffectivenessMatrix B;      // 4 x n, per rpm^2
  RotorVector speed_min_rpm;  // per rotor
  RotorVector speed_max_rpm;
  RotorVector spin;  // +1 ccw seen from above (+d Omega^2 about z_B), -1 cw
  double mass_kg = 1.6;
  double gravity_mps2 = 9.81;
  Vec3 inertia_kgm2{0.0176, 0.0176, 0.0362};
  double rotor_inertia_kgm2 = 6.5e-5;           // J_T (gyroscopic moment of the spinning rotors)
  double motor_bandwidth_radps = 30.0;          // actuator model when rotor speeds are not measured
  Vec3 drag_rotational_Nms2{1e-3, 1e-3, 1e-3};  // k p|p| per axis

  /// Throws std::invalid_argument "airframe.key = value: expected ...".
  void validate() const;

  /// Hub position of rotor i in the body frame from its column (x = My / T, y = -Mx / T).
  Vec3 rotor_position_m(int i) const;
};

/// The controller's model of `vehicle`: B, speed limits and spins from model::Airframe(vehicle)
/// (any rotor count and layout the vehicle format allows), mass, g, inertia, J_T and rotational
/// drag from the parameters; the motor bandwidth is the slowest rotor's omega_0 (one actuator
/// model for all rotors). Throws std::invalid_argument.
FtcAirframe ftc_airframe(const model::VehicleParams& vehicle);

/// The same with the rotors replaced: hubs at `positions_m` (body FRD, m) with `spins` (+1 ccw,
/// -1 cw), the vehicle's b, d and limits on every rotor.
FtcAirframe airframe_from_geometry(const model::VehicleParams& vehicle, const Vec3* positions_m,
                                   const double* spins, int n_rotors);

}  // namespace rotorftc::control::ftc
