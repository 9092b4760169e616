// The IMU as a stage of the sensor chain: its gyro delay, its gyro faults, its sample clock.
// Noise off, so every reading is the truth it was given plus what the test expects.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "rotorftc/sensors/imu_sensor.hpp"
#include "rotorftc/sensors/rotor_speed.hpp"

namespace rotorftc::sensors {
namespace {

/// Feeds the rates omega(n) = (n, 2n, 3n) at t = n * period and returns the gyro delivered.
struct Feed {
  model::PlantState x;
  Vec3 force = Vec3(0, 0, -9.81);
  SensorFrame frame;
  double period = 2e-3;
  Vec3 rate(int n) const { return Vec3(n, 2.0 * n, 3.0 * n); }
  void reset(Sensor& s, const Vec3& omega0) {
    x.omega_B_radps = omega0;
    s.reset(1, Truth{0.0, x, force}, &frame);
  }
  Vec3 at(Sensor& s, int n) {
    x.omega_B_radps = rate(n);
    s.sample(Truth{n * period, x, force}, &frame);
    return frame.imu.gyro_B_radps;
  }
};

TEST(ImuSensor, GyroDelaySeesEachSampleExactlyKSamplesLateWithItsTime) {
  for (int k : {0, 1, 3, ImuSensorConfig::kMaxDelaySamples}) {
    ImuSensorConfig c;
    c.gyro_delay_samples = k;
    ImuSensor imu(c, nullptr);
    Feed f;
    f.reset(imu, Vec3(-1, -1, -1));  // the truth at reset fills the delay line
    for (int n = 0; n < 30; ++n) {
      const Vec3 got = f.at(imu, n);
      const Vec3 expected = n >= k ? f.rate(n - k) : Vec3(-1, -1, -1);
      EXPECT_EQ(got, expected) << "delay " << k << " sample " << n;
      EXPECT_DOUBLE_EQ(f.frame.gyro_t_s, n >= k ? (n - k) * f.period : 0.0) << k << " " << n;
      EXPECT_DOUBLE_EQ(f.frame.accel_t_s, n * f.period);  // the accelerometer is not delayed
    }
  }
}

TEST(ImuSensor, RejectsADelayOutsideItsLine) {
  ImuSensorConfig c;
  c.gyro_delay_samples = ImuSensorConfig::kMaxDelaySamples + 1;
  EXPECT_THROW(ImuSensor(c, nullptr), std::invalid_argument);
  c.gyro_delay_samples = -1;
  EXPECT_THROW(ImuSensor(c, nullptr), std::invalid_argument);
}

model::FaultEvent gyro_fault(model::FaultTarget target, int axis, double loss, double t0) {
  model::FaultEvent e;
  e.target = target;
  e.axis = axis;
  e.loss = loss;
  e.t_start_s = t0;
  return e;
}

TEST(ImuSensor, BiasedGyroAxisReadsLevelTimesBiasMoreFromTheOnset) {
  model::FaultSchedule faults(4);
  model::FaultEvent e = gyro_fault(model::FaultTarget::kGyroBias, 1, 0.5, 0.01);
  e.bias_radps = 0.2;
  faults.add(e);
  ImuSensor imu(ImuSensorConfig{}, &faults);
  Feed f;
  f.reset(imu, Vec3::Zero());
  for (int n = 0; n < 10; ++n) {
    const Vec3 got = f.at(imu, n);
    const double t = n * f.period;
    Vec3 expected = f.rate(n);
    if (t >= 0.01) expected[1] += 0.5 * 0.2;  // y axis, level 0.5 of 0.2 rad/s
    EXPECT_EQ(got, expected) << n;
  }
}

TEST(ImuSensor, StuckGyroAxisHoldsItsReadingAtTheOnsetAndFreesWhenTheFaultEnds) {
  model::FaultSchedule faults(4);
  model::FaultEvent e = gyro_fault(model::FaultTarget::kGyroStuck, 2, 1.0, 0.005);
  e.t_end_s = 0.0141;
  faults.add(e);
  ImuSensor imu(ImuSensorConfig{}, &faults);
  Feed f;
  f.reset(imu, Vec3::Zero());
  for (int n = 0; n < 12; ++n) {
    const Vec3 got = f.at(imu, n);
    const double t = n * f.period;
    Vec3 expected = f.rate(n);
    if (t >= 0.005 && t < 0.0141) expected[2] = f.rate(3)[2];  // held from sample 3 (t = 6 ms)
    EXPECT_EQ(got, expected) << n;
  }
}

TEST(ImuSensor, HalfStuckAxisBlendsHalfway) {
  model::FaultSchedule faults(4);
  faults.add(gyro_fault(model::FaultTarget::kGyroStuck, 0, 0.5, 0.0));
  ImuSensor imu(ImuSensorConfig{}, &faults);
  Feed f;
  f.reset(imu, Vec3::Zero());
  f.at(imu, 0);  // held at 0
  EXPECT_DOUBLE_EQ(f.at(imu, 8)[0], 0.5 * 8.0);
  EXPECT_DOUBLE_EQ(f.at(imu, 8)[1], 16.0);  // other axes untouched
}

TEST(ImuSensor, RotorFaultsDoNotTouchTheGyro) {
  model::FaultSchedule faults(4);
  model::FaultEvent e;
  e.loss = 1.0;
  faults.add(e);
  ImuSensor imu(ImuSensorConfig{}, &faults);
  Feed f;
  f.reset(imu, Vec3::Zero());
  EXPECT_EQ(f.at(imu, 5), f.rate(5));
}

TEST(ImuSensor, ASlowerClockHoldsTheLastReadingBetweenSamples) {
  ImuSensorConfig c;
  c.period_s = 3 * 2e-3;  // every third control step
  ImuSensor imu(c, nullptr);
  Feed f;
  f.reset(imu, Vec3::Zero());
  for (int n = 0; n < 9; ++n) EXPECT_EQ(f.at(imu, n), f.rate(n - n % 3)) << n;
}

TEST(RotorSpeedSensor, ReadsTheTrueSpeedsWithTheirTime) {
  RotorSpeedParams p;
  p.rate_hz = 500;  // at the control rate, no noise, no delay: the truth of every step
  RotorSpeedSensor s(p, 2e-3);
  model::PlantState x;
  x.rotor_speed_rpm = RotorVector::Constant(6, 4000.0);
  const Vec3 force = Vec3::Zero();
  SensorFrame frame;
  EXPECT_FALSE(frame.has_rotor_speed);
  s.reset(1, Truth{0.0, x, force}, &frame);
  x.rotor_speed_rpm[2] = 4100.0;
  s.sample(Truth{0.5, x, force}, &frame);
  EXPECT_TRUE(frame.has_rotor_speed);
  EXPECT_EQ(frame.rotor_speed_rpm, x.rotor_speed_rpm);
  EXPECT_EQ(frame.rotor_speed_t_s, 0.5);
}

}  // namespace
}  // namespace rotorftc::sensors
