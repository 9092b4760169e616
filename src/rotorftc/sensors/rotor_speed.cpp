#include "rotorftc/sensors/rotor_speed.hpp"

namespace rotorftc::sensors {

void RotorSpeedSensor::reset(std::uint64_t, const Truth& truth, SensorFrame* frame) {
  sample(truth, frame);
}

void RotorSpeedSensor::sample(const Truth& truth, SensorFrame* frame) {
  frame->rotor_speed_rpm = truth.state.rotor_speed_rpm;
  frame->rotor_speed_t_s = truth.t_s;
  frame->has_rotor_speed = true;
}

}  // namespace rotorftc::sensors
