#pragma once
// The fault-tolerant controller's model of the airframe: N rotors as data. B (4 x n) maps the
// squared rotor speeds Omega_i^2 (rpm^2) to the wrench [T, Mx, My, Mz] (body FRD, T along -z_B),
// for healthy rotors; the controller multiplies column i by its estimated effectiveness.
#include "rotorftc/math/types.hpp"
#include "rotorftc/model/vehicle_params.hpp"

namespace rotorftc::control::ftc {

struct Airframe {
  int n_rotors = 0;
  EffectivenessMatrix B;             // 4 x n, per rpm^2
  RotorVector speed_min_rpm;         // per rotor
  RotorVector speed_max_rpm;
  RotorVector spin;                  // +1 ccw seen from above (+d Omega^2 about z_B), -1 cw
  double mass_kg = 1.6;
  double gravity_mps2 = 9.81;
  Vec3 inertia_kgm2{0.0176, 0.0176, 0.0362};
  double rotor_inertia_kgm2 = 6.5e-5;   // J_T (gyroscopic moment of the spinning rotors)
  double motor_bandwidth_radps = 30.0;  // actuator model when rotor speeds are not measured
  Vec3 drag_rotational_Nms2{1e-3, 1e-3, 1e-3};  // k p|p| per axis

  /// Throws std::invalid_argument "airframe.key = value: expected ...".
  void validate() const;

  /// Hub position of rotor i in the body frame from its column (x = My / T, y = -Mx / T).
  Vec3 rotor_position_m(int i) const;
};

/// B and limits built from geometry: T_i = b Omega^2 along -z_B at hub (x_i, y_i), yaw reaction
/// s_i d Omega^2 (vehicle_format.md). For now the "+" S500 of model::VehicleParams: rotor 1 right
/// (+y) ccw, 2 left ccw, 3 front (+x) cw, 4 rear cw.
Airframe plus_quad_airframe(const model::VehicleParams& vehicle);

/// Airframe from hub positions (body FRD, m) and spins, with the vehicle's b, d and limits.
Airframe airframe_from_geometry(const model::VehicleParams& vehicle, const Vec3* positions_m,
                                const double* spins, int n_rotors);

}  // namespace rotorftc::control::ftc
