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
#include "rotorftc/model/vehicle_params.hpp"
#include "rotorftc/param/schema.hpp"

namespace rotorftc::scenario {

struct ModelErrorParams {
  static constexpr int kMaxGyroDelaySteps = 20;  // sensors::ImuSensorConfig::kMaxDelaySamples

  double inertia_scale = 1.0;          // controller's [Ixx, Iyy, Izz] / true
  double mass_scale = 1.0;             // controller's mass / true
  double motor_bandwidth_scale = 1.0;  // controller's omega_0 / true (every rotor)
  double thrust_coeff_scale = 1.0;     // controller's b / true (every rotor)
  double torque_coeff_scale = 1.0;     // controller's d / true (every rotor)
  int gyro_delay_steps = 0;            // the controller sees the gyro this many steps late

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
  }

  bool none() const {
    return inertia_scale == 1.0 && mass_scale == 1.0 && motor_bandwidth_scale == 1.0 &&
           thrust_coeff_scale == 1.0 && torque_coeff_scale == 1.0 && gyro_delay_steps == 0;
  }
};

/// The controller's model of `vehicle` under the model error `e` (per-rotor coefficients scaled
/// as well as the vehicle-wide ones).
model::VehicleParams controller_model(const ModelErrorParams& e,
                                      const model::VehicleParams& vehicle);

}  // namespace rotorftc::scenario
