#pragma once
// The sensor stage: plant truth -> sensors -> estimator -> controller -> actuator -> plant.
// Each sensor samples the true state at its own rate (at control steps: a sensor is sampled at
// most once per control step), may deliver its sample late (a delay line, in samples), adds its
// own noise and acts out the faults aimed at it; it writes a time-stamped reading into the
// SensorFrame that the estimator and the controller read. The registry of sensors is
// scenario/stages.cpp; docs/architecture.md shows how to add one.
#include <cstdint>

#include "rotorftc/math/types.hpp"
#include "rotorftc/model/multirotor.hpp"
#include "rotorftc/sensors/imu.hpp"

namespace rotorftc::sensors {

/// What the sensors measure at one control step: the true state and specific force at t_s.
struct Truth {
  double t_s;
  const model::PlantState& state;
  const Vec3& specific_force_B_mps2;  // what an accelerometer senses (body frame)
};

/// Every sensor's latest reading, each with the time it was measured (a delayed reading is
/// older than the control step that reads it). A sensor that is not fitted leaves its `has_`
/// false. A new sensor adds its reading here.
struct SensorFrame {
  // IMU (imu.hpp): the gyro's reading may be older than the accelerometer's (gyro delay).
  ImuSample imu;
  double gyro_t_s = 0.0;
  double accel_t_s = 0.0;
  bool has_imu = false;
  // Rotor-speed telemetry from the ESCs (rotor_speed.hpp).
  RotorVector rotor_speed_rpm;
  double rotor_speed_t_s = 0.0;
  bool has_rotor_speed = false;
};

/// One sensor. sample() is called at every control step (a virtual call per control step, none
/// per physics step) and never throws or allocates.
class Sensor {
 public:
  virtual ~Sensor() = default;
  virtual const char* name() const = 0;
  /// Starts a flight: the noise reseeded from the flight's master seed, delay lines full of the
  /// truth at t = 0 (the sensor at rest before the flight), the fault state cleared; writes a
  /// noise-free reading of `truth` into the frame.
  virtual void reset(std::uint64_t seed, const Truth& truth, SensorFrame* frame) = 0;
  /// At a control step: samples when a sample is due and writes the reading it delivers now.
  virtual void sample(const Truth& truth, SensorFrame* frame) = 0;
};

/// A sensor's sample clock: due at t = 0 and then every period_s (0: at every call).
class SampleClock {
 public:
  explicit SampleClock(double period_s = 0.0) : period_s_(period_s) {}
  void reset() { next_s_ = 0.0; }
  bool due(double t_s) {
    if (t_s + 1e-9 < next_s_) return false;
    next_s_ += period_s_;
    if (next_s_ <= t_s) next_s_ = t_s + period_s_;  // never fall behind (late first call)
    return true;
  }
  double period_s() const { return period_s_; }

 private:
  double period_s_;
  double next_s_ = 0.0;
};

}  // namespace rotorftc::sensors
