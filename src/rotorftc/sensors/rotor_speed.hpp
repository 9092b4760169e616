#pragma once
// Rotor-speed telemetry from the ESCs as a stage of the sensor chain (sensor.hpp): the true
// rotor speeds at every control step, no noise and no delay (sensors.measured_rotor_speed
// fits it; without it the controllers fly on their actuator models).
#include "rotorftc/sensors/sensor.hpp"

namespace rotorftc::sensors {

class RotorSpeedSensor final : public Sensor {
 public:
  const char* name() const override { return "rotor_speed"; }
  void reset(std::uint64_t seed, const Truth& truth, SensorFrame* frame) override;
  void sample(const Truth& truth, SensorFrame* frame) override;
};

}  // namespace rotorftc::sensors
