#include "rotorftc/model/vehicle_params.hpp"
#include "rotorftc/math/require.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace rotorftc::model {
namespace {


}  // namespace

void VehicleParams::validate() const {
  require(mass_kg > 0 && mass_kg < 1e4, "mass_kg", mass_kg, "a finite value in (0, 1e4)");
  require(gravity_mps2 >= 0 && gravity_mps2 < 100, "gravity_mps2", gravity_mps2,
          "a finite value in [0, 100)");
  const char* inertia_keys[3] = {"inertia_kgm2[0] (Ixx)", "inertia_kgm2[1] (Iyy)",
                                 "inertia_kgm2[2] (Izz)"};
  for (int i = 0; i < 3; ++i)
    require(inertia_kgm2[i] > 0 && inertia_kgm2[i] < 1e4, inertia_keys[i], inertia_kgm2[i],
            "a finite value in (0, 1e4)");
  // A rigid body's principal moments obey Izz <= Ixx + Iyy; MODEL.md's S500 values break it by
  // 3% (measurement error), so it is not enforced here (see docs/model.md).
  require(arm_length_m > 0 && arm_length_m < 100, "arm_length_m", arm_length_m,
          "a finite value in (0, 100)");
  require(thrust_coeff_N_per_rpm2 > 0 && thrust_coeff_N_per_rpm2 < 1, "thrust_coeff_N_per_rpm2",
          thrust_coeff_N_per_rpm2, "a finite value in (0, 1)");
  require(torque_coeff_Nm_per_rpm2 > 0 && torque_coeff_Nm_per_rpm2 < 1,
          "torque_coeff_Nm_per_rpm2", torque_coeff_Nm_per_rpm2, "a finite value in (0, 1)");
  require(rotor_inertia_kgm2 >= 0 && rotor_inertia_kgm2 < 1, "rotor_inertia_kgm2",
          rotor_inertia_kgm2, "a finite value in [0, 1)");
  require(motor_bandwidth_radps > 0 && motor_bandwidth_radps < 1e5, "motor_bandwidth_radps",
          motor_bandwidth_radps, "a finite value in (0, 1e5)");
  require(motor_gain > 0 && motor_gain < 100, "motor_gain", motor_gain,
          "a finite value in (0, 100)");
  require(rotor_speed_min_rpm >= 0 && rotor_speed_min_rpm < 1e6, "rotor_speed_min_rpm",
          rotor_speed_min_rpm, "a finite value in [0, 1e6)");
  require(rotor_speed_max_rpm > rotor_speed_min_rpm && rotor_speed_max_rpm < 1e6,
          "rotor_speed_max_rpm", rotor_speed_max_rpm,
          "a finite value above rotor_speed_min_rpm and below 1e6");
  const char* drag_t[3] = {"drag_translational_Nspm[0] (kx)", "drag_translational_Nspm[1] (ky)",
                           "drag_translational_Nspm[2] (kz)"};
  const char* drag_r[3] = {"drag_rotational_Nms2[0] (k_phi)", "drag_rotational_Nms2[1] (k_theta)",
                           "drag_rotational_Nms2[2] (k_psi)"};
  for (int i = 0; i < 3; ++i) {
    require(drag_translational_Nspm[i] >= 0 && drag_translational_Nspm[i] < 1e3, drag_t[i],
            drag_translational_Nspm[i], "a finite value in [0, 1e3)");
    require(drag_rotational_Nms2[i] >= 0 && drag_rotational_Nms2[i] < 1e3, drag_r[i],
            drag_rotational_Nms2[i], "a finite value in [0, 1e3)");
  }
}

double VehicleParams::hover_speed_rpm() const {
  return std::sqrt(mass_kg * gravity_mps2 / (4.0 * thrust_coeff_N_per_rpm2));
}

}  // namespace rotorftc::model
