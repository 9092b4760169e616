#include "rotorftc/scenario/stages.hpp"

#include <stdexcept>
#include <string>

#include "rotorftc/estimation/truth.hpp"
#include "rotorftc/scenario/scenario.hpp"
#include "rotorftc/sensors/imu_sensor.hpp"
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

std::unique_ptr<sensors::Sensor> make_rotor_speed(const StageInputs&) {
  return std::make_unique<sensors::RotorSpeedSensor>();
}

}  // namespace

const std::vector<SensorEntry>& sensor_registry() {
  static const std::vector<SensorEntry> registry = {
      {"imu",
       "gyro and accelerometer at the control rate: bias and white noise (sensors.gyro.*, "
       "sensors.accel.*), the gyro model_error.gyro_delay_steps samples late, gyro faults",
       [](const Scenario&) { return true; }, &make_imu},
      {"rotor_speed", "ESC rotor-speed telemetry, exact (sensors.measured_rotor_speed)",
       [](const Scenario& s) { return s.measured_rotor_speed; }, &make_rotor_speed},
  };
  return registry;
}

const std::vector<EstimatorEntry>& estimator_registry() {
  static const std::vector<EstimatorEntry> registry = {
      {"truth", "the true position, velocity, attitude and rates (a perfect estimator)",
       [](const StageInputs&) -> std::unique_ptr<estimation::Estimator> {
         return std::make_unique<estimation::TruthEstimator>();
       }},
  };
  return registry;
}

const std::vector<ActuatorEntry>& actuator_registry() {
  static const std::vector<ActuatorEntry> registry = {
      {"esc", "each motor gets its command; actuator faults hold a motor's command in place",
       [](const StageInputs& in) -> std::unique_ptr<sim::Actuator> {
         return std::make_unique<sim::EscActuator>(in.faults);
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
