#include "rotorftc/scenario/stages.hpp"

#include <stdexcept>
#include <string>

#include "rotorftc/estimation/complementary.hpp"
#include "rotorftc/estimation/ekf.hpp"
#include "rotorftc/estimation/truth.hpp"
#include "rotorftc/scenario/scenario.hpp"
#include "rotorftc/sensors/imu_sensor.hpp"
#include "rotorftc/sensors/magnetometer.hpp"
#include "rotorftc/sensors/position_fix.hpp"
#include "rotorftc/sensors/rotor_speed.hpp"

namespace rotorftc::scenario {
namespace {

std::unique_ptr<sensors::Sensor> make_imu(const StageInputs& in) {
  sensors::ImuSensorConfig c;
  c.noise = in.scenario.imu;
  c.period_s = in.control_period_s;
  c.gyro_delay_samples = in.scenario.model_error.gyro_delay_steps;
  return std::make_unique<sensors::ImuSensor>(c, in.faults);
}

std::unique_ptr<sensors::Sensor> make_rotor_speed(const StageInputs& in) {
  return std::make_unique<sensors::RotorSpeedSensor>(in.scenario.rotor_speed, in.control_period_s);
}

std::unique_ptr<sensors::Sensor> make_position_fix(const StageInputs& in) {
  return std::make_unique<sensors::PositionFixSensor>(in.scenario.position_fix,
                                                      in.control_period_s);
}

std::unique_ptr<sensors::Sensor> make_mag(const StageInputs& in) {
  return std::make_unique<sensors::MagSensor>(in.scenario.mag);
}

}  // namespace

const std::vector<SensorEntry>& sensor_registry() {
  static const std::vector<SensorEntry> registry = {
      {"imu",
       "gyro and accelerometer at the control rate or sensors.imu.rate_hz: bias, bias walk, "
       "white noise and range (sensors.gyro.*, sensors.accel.*), lever arm "
       "(sensors.imu.position_m), sensors.imu.delay_s late (the gyro "
       "model_error.gyro_delay_steps samples later still), gyro faults",
       [](const Scenario&) { return true; }, &make_imu},
      {"rotor_speed", "ESC rotor-speed telemetry: rate, delay, noise (sensors.rotor_speed.*)",
       [](const Scenario& s) { return s.rotor_speed.fitted(); }, &make_rotor_speed},
      {"position", "position (and GPS velocity) fix: mocap or gps (sensors.position.*)",
       [](const Scenario& s) { return s.position_fix.fitted(); }, &make_position_fix},
      {"mag", "magnetometer: noise, hard-iron offset (sensors.mag.*)",
       [](const Scenario& s) { return s.mag.fitted(); }, &make_mag},
  };
  return registry;
}

const std::vector<EstimatorEntry>& estimator_registry() {
  static const std::vector<EstimatorEntry> registry = {
      {"truth", "the true position, velocity, attitude and rates (a perfect estimator)",
       [](const StageInputs& in) -> std::unique_ptr<estimation::Estimator> {
         return std::make_unique<estimation::TruthEstimator>(in.scenario.imu.position_m);
       }},
      {"ekf",
       "error-state Kalman filter on the IMU: position, velocity, attitude, gyro and "
       "accelerometer biases; position fix, GPS velocity and magnetometer updates applied at "
       "their measurement times (estimator.ekf.*)",
       [](const StageInputs& in) -> std::unique_ptr<estimation::Estimator> {
         const Scenario& s = in.scenario;
         return std::make_unique<estimation::EkfEstimator>(
             s.estimator.ekf, s.imu, s.position_fix, s.mag, s.vehicle.gravity_mps2);
       }},
      {"complementary",
       "attitude and rate filter with lever-arm correction (Sun et al. 2021), position and "
       "velocity from the position fix (estimator.complementary.*)",
       [](const StageInputs& in) -> std::unique_ptr<estimation::Estimator> {
         const Scenario& s = in.scenario;
         return std::make_unique<estimation::ComplementaryEstimator>(
             s.estimator.complementary, s.imu, s.mag, s.vehicle.gravity_mps2);
       }},
  };
  return registry;
}

const std::vector<ActuatorEntry>& actuator_registry() {
  static const std::vector<ActuatorEntry> registry = {
      {"esc",
       "each motor gets its command actuator.delay_s late; actuator faults hold a motor's "
       "command in place",
       [](const StageInputs& in) -> std::unique_ptr<sim::Actuator> {
         return std::make_unique<sim::EscActuator>(
             in.faults,
             sim::EscActuator::delay_steps(in.scenario.actuator_delay_s, in.control_period_s));
       }},
  };
  return registry;
}

std::vector<std::string> estimator_type_names() {
  std::vector<std::string> names;
  for (const auto& e : estimator_registry()) names.emplace_back(e.name);
  return names;
}

std::vector<std::string> actuator_type_names() {
  std::vector<std::string> names;
  for (const auto& e : actuator_registry()) names.emplace_back(e.name);
  return names;
}

std::vector<std::unique_ptr<sensors::Sensor>> make_sensors(const StageInputs& in) {
  std::vector<std::unique_ptr<sensors::Sensor>> out;
  for (const auto& e : sensor_registry())
    if (e.fitted(in.scenario)) out.push_back(e.make(in));
  return out;
}

std::unique_ptr<estimation::Estimator> make_estimator(const StageInputs& in) {
  for (const auto& e : estimator_registry())
    if (in.scenario.estimator_type == e.name) return e.make(in);
  throw std::invalid_argument("estimator.type = " + in.scenario.estimator_type +
                              ": unknown estimator");
}

std::unique_ptr<sim::Actuator> make_actuator(const StageInputs& in) {
  for (const auto& e : actuator_registry())
    if (in.scenario.actuator_type == e.name) return e.make(in);
  throw std::invalid_argument("actuator.type = " + in.scenario.actuator_type +
                              ": unknown actuator");
}

}  // namespace rotorftc::scenario
