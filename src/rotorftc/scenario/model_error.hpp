#pragma once
// Model error the controller does not know about (`model_error.*`): the controller's model of the
// vehicle is the true vehicle with these factors applied, and the controller may see the gyro a
// whole number of control steps late. They act on what the controller is built from and what it
// observes, never on the plant: make_controller (controllers.cpp) builds every controller type
// from controller_model(), the IMU sensor stage (sensors/imu_sensor.hpp, built in stages.cpp)
// delivers the gyro gyro_delay_steps samples late, and the flight builder builds the plant from
// the vehicle alone (true_vehicle). Python's Simulation.step_attitude / step_rates fly the same.
//
// The one way to state model error: the former `uncertainty.*` keys ("true / model", scaling the
// plant) are refused with the model_error key and value that give the same ratio
// (scenario.cpp).
#include <vector>

#include "rotorftc/model/vehicle_params.hpp"
#include "rotorftc/param/schema.hpp"

namespace rotorftc::scenario {

/// One rotor's model error, on top of the vehicle-wide factors (model_error.rotors[]): a
/// randomised vehicle whose rotors differ from each other and from the datasheet.
struct RotorModelError {
  double thrust_coeff_scale = 1.0;     // controller's b_i / true b_i
  double torque_coeff_scale = 1.0;     // controller's d_i / true d_i
  double motor_bandwidth_scale = 1.0;  // controller's omega_0,i / true omega_0,i

  template <class V>
  static void fields(V& v) {
    using param::Range;
    using R = RotorModelError;
    v.number("thrust_coeff_scale", &R::thrust_coeff_scale, "", Range::closed(0.1, 10),
             "the controller's thrust coefficient of this rotor / its true one, times the "
             "vehicle-wide model_error.thrust_coeff_scale; 1: no error");
    v.number("torque_coeff_scale", &R::torque_coeff_scale, "", Range::closed(0.1, 10),
             "the same for the torque coefficient d");
    v.number("motor_bandwidth_scale", &R::motor_bandwidth_scale, "", Range::closed(0.1, 10),
             "the same for the motor bandwidth omega_0");
  }
  bool none() const {
    return thrust_coeff_scale == 1.0 && torque_coeff_scale == 1.0 && motor_bandwidth_scale == 1.0;
  }
};

struct ModelErrorParams {
  static constexpr int kMaxGyroDelaySteps = 20;  // sensors::ImuSensorConfig::kMaxDelaySamples

  double inertia_scale = 1.0;          // controller's [Ixx, Iyy, Izz] / true
  double mass_scale = 1.0;             // controller's mass / true
  double motor_bandwidth_scale = 1.0;  // controller's omega_0 / true (every rotor)
  double thrust_coeff_scale = 1.0;     // controller's b / true (every rotor)
  double torque_coeff_scale = 1.0;     // controller's d / true (every rotor)
  int gyro_delay_steps = 0;            // the controller sees the gyro this many steps late
  // Where the true centre of mass lies in the controller's body frame (FRD): the controller's
  // rotor positions are the true ones (about the true CoM) plus this.
  double com_offset_x_m = 0.0, com_offset_y_m = 0.0, com_offset_z_m = 0.0;
  Vec3 com_offset_m() const { return {com_offset_x_m, com_offset_y_m, com_offset_z_m}; }
  std::vector<RotorModelError> rotors;  // per rotor, item i for rotor i + 1; none: no error

  template <class V>
  static void fields(V& v) {
    using param::Range;
    using P = ModelErrorParams;
    v.number("inertia_scale", &P::inertia_scale, "", Range::closed(0.1, 10),
             "the controller's inertia / the true inertia (all three axes); 1: no error");
    v.number("mass_scale", &P::mass_scale, "", Range::closed(0.1, 10),
             "the controller's mass / the true mass; 1: no error");
    v.number("motor_bandwidth_scale", &P::motor_bandwidth_scale, "", Range::closed(0.1, 10),
             "the controller's motor bandwidth omega_0 (its actuator model) / the true one; 1: no "
             "error");
    v.number("thrust_coeff_scale", &P::thrust_coeff_scale, "", Range::closed(0.1, 10),
             "the controller's thrust coefficient b / the true one (every rotor); 1: no error");
    v.number("torque_coeff_scale", &P::torque_coeff_scale, "", Range::closed(0.1, 10),
             "the controller's torque coefficient d / the true one (every rotor); 1: no error");
    v.integer("gyro_delay_steps", &P::gyro_delay_steps, "steps",
              Range::closed(0, kMaxGyroDelaySteps),
              "the controller sees the gyro this many control steps late; 0: no delay");
    // Three number keys rather than one [x, y, z], so that a campaign can sample each.
    v.number("com_offset_x_m", &P::com_offset_x_m, "m", Range::closed(-0.5, 0.5),
             "where the true centre of mass lies in the controller's body frame, x (forward): "
             "the controller's rotor positions are the true ones (about the true CoM) plus the "
             "offset; 0: no error");
    v.number("com_offset_y_m", &P::com_offset_y_m, "m", Range::closed(-0.5, 0.5),
             "the same, y (right)");
    v.number("com_offset_z_m", &P::com_offset_z_m, "m", Range::closed(-0.5, 0.5),
             "the same, z (down)");
    v.list("rotors", &P::rotors, static_cast<std::size_t>(kMaxRotors), "",
           "per-rotor model error, item i for rotor i (at most the vehicle's rotor count), on "
           "top of the vehicle-wide factors; default: none");
  }

  bool none() const {
    return inertia_scale == 1.0 && mass_scale == 1.0 && motor_bandwidth_scale == 1.0 &&
           thrust_coeff_scale == 1.0 && torque_coeff_scale == 1.0 && gyro_delay_steps == 0 &&
           com_offset_m().isZero(0.0) && rotors_none();
  }
  bool rotors_none() const {
    for (const auto& r : rotors)
      if (!r.none()) return false;
    return true;
  }
};

/// The controller's model of `vehicle` under the model error `e` (per-rotor coefficients scaled
/// as well as the vehicle-wide ones).
model::VehicleParams controller_model(const ModelErrorParams& e,
                                      const model::VehicleParams& vehicle);

}  // namespace rotorftc::scenario
