#pragma once
// Physical parameters of a "+" quadrotor (MODEL.md sections 2-3). Defaults: the reconstructed S500.
#include <string>

#include "rotorftc/math/types.hpp"

namespace rotorftc::model {

inline constexpr int kNumRotors = 4;

struct VehicleParams {
  std::string name = "s500";
  double mass_kg = 1.6;
  double gravity_mps2 = 9.81;
  Vec3 inertia_kgm2{0.0176, 0.0176, 0.0362};      // Ixx, Iyy, Izz (body FRD principal axes)
  double arm_length_m = 0.243;                     // l: centre of mass to each rotor
  double thrust_coeff_N_per_rpm2 = 7.89 / (6250.0 * 6250.0);        // b (Eq. 6), ~2.0198e-7
  double torque_coeff_Nm_per_rpm2 = 2.07e-2 * 7.89 / (6250.0 * 6250.0);  // d = k b (Eq. 6)
  double rotor_inertia_kgm2 = 6.5e-5;              // J_T, one propeller plus motor bell
  double motor_bandwidth_radps = 30.0;             // omega_0 (Eq. 5)
  double motor_gain = 1.0;                         // K (Eq. 5), rpm per rpm of command
  double rotor_speed_min_rpm = 0.0;                // command saturation (Sec. 2e)
  double rotor_speed_max_rpm = 6250.0;
  Vec3 drag_translational_Nspm{0.25, 0.25, 0.25};  // kx, ky, kz on air-relative velocity (NED)
  Vec3 drag_rotational_Nms2{1.0e-3, 1.0e-3, 1.0e-3};  // k_phi, k_theta, k_psi (p|p| form)

  /// Throws std::invalid_argument naming the field, the value and the expected range.
  void validate() const;

  /// Hover rotor speed sqrt(m g / (4 b)) of the healthy vehicle (rpm).
  double hover_speed_rpm() const;
};

}  // namespace rotorftc::model
