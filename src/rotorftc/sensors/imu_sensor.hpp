#pragma once
// The IMU as a stage of the sensor chain (sensor.hpp): gyro and accelerometer sampled every
// control period (or at sensors.imu.rate_hz) with the noise, bias walk and range of
// sensors::Imu (sensors.gyro.*, sensors.accel.*), the accelerometer at sensors.imu.position_m
// from the centre of mass (it senses omega x (omega x r) + omega_dot x r more; omega_dot is the
// change of the true rate over the last control period), both delivered sensors.imu.delay_s
// late, then the gyro delay_samples samples later still (model_error.gyro_delay_steps), and the
// gyro faults of the schedule (faults[].target gyro_bias, gyro_stuck) acted out on their axes
// before the delays (the sensor fails; the delay is in what carries its samples).
#include <array>

#include "rotorftc/model/fault.hpp"
#include "rotorftc/sensors/sensor.hpp"

namespace rotorftc::sensors {

struct ImuSensorConfig {
  static constexpr int kMaxDelaySamples = 20;
  static constexpr int kLineSlots = 512;  // sensors.imu.delay_s / sample period + 2 at most
  ImuParams noise;          // with rate_hz, delay_s, position_m
  double period_s = 2e-3;   // the control period: one sample per period unless noise.rate_hz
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
  Vec3 lever_arm(const Truth& truth);  // omega x (omega x r) + omega_dot x r
  void deliver(const ImuSample& s, double t_s, SensorFrame* frame);

  ImuSensorConfig config_;
  double sample_period_s_;
  Imu imu_;
  SampleClock clock_;
  bool has_lever_ = false;
  Vec3 last_omega_ = Vec3::Zero();
  double last_t_s_ = 0.0;
  long delivered_seq_ = 0;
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
  // Last: the 36 kB line of sensors.imu.delay_s, untouched without that delay (a batch of
  // thousands of flights then touches one page of the IMU per step, not two).
  DelayLine<ImuSample, ImuSensorConfig::kLineSlots> imu_line_;
};

}  // namespace rotorftc::sensors
