#pragma once
// The IMU as a stage of the sensor chain (sensor.hpp): gyro and accelerometer sampled every
// period_s (the control period) with the noise of sensors::Imu (sensors.gyro.*, sensors.accel.*),
// the gyro delivered delay_samples samples late (model_error.gyro_delay_steps), and the gyro
// faults of the schedule (faults[].target gyro_bias, gyro_stuck) acted out on their axes
// before the delay (the sensor fails; the delay is in what carries its samples).
#include <array>

#include "rotorftc/model/fault.hpp"
#include "rotorftc/sensors/sensor.hpp"

namespace rotorftc::sensors {

struct ImuSensorConfig {
  static constexpr int kMaxDelaySamples = 20;
  ImuParams noise;
  double period_s = 2e-3;  // one sample per period (and the noise's sampling interval)
  int gyro_delay_samples = 0;
};

class ImuSensor final : public Sensor {
 public:
  /// `faults` (may be null) must outlive the sensor; its gyro events are read at reset(). Throws
  /// std::invalid_argument for a bad configuration.
  ImuSensor(const ImuSensorConfig& config, const model::FaultSchedule* faults);
  const char* name() const override { return "imu"; }
  void reset(std::uint64_t seed, const Truth& truth, SensorFrame* frame) override;
  void sample(const Truth& truth, SensorFrame* frame) override;

 private:
  void apply_faults(double t_s, Vec3* gyro);

  ImuSensorConfig config_;
  Imu imu_;
  SampleClock clock_;
  const model::FaultSchedule* faults_;
  // Gyro faults of the schedule: event index, whether active, the axis value held at onset.
  std::array<int, model::FaultSchedule::kMaxEvents> gyro_events_{};
  std::array<bool, model::FaultSchedule::kMaxEvents> active_{};
  std::array<double, model::FaultSchedule::kMaxEvents> held_{};
  int n_gyro_events_ = 0;
  // The delay line: line_[head_] is the sample of delay_samples samples ago, with its time.
  std::array<Vec3, ImuSensorConfig::kMaxDelaySamples> line_{};
  std::array<double, ImuSensorConfig::kMaxDelaySamples> line_t_{};
  int head_ = 0;
};

}  // namespace rotorftc::sensors
