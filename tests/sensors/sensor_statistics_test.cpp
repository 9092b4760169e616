// The sensor models against their definitions: the white-noise density and the bias random walk
// read back from the Allan deviation (IEEE Std 952: sigma_A(tau) = N / sqrt(tau) for white
// noise, K sqrt(tau / 3) for a random walk), delays read back as the lag of the largest
// cross-correlation between truth and reading, the range as a saturation, and the lever arm as
// the centripetal and tangential acceleration of a point at r on a rotating body.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "rotorftc/math/random.hpp"
#include "rotorftc/sensors/imu_sensor.hpp"
#include "rotorftc/sensors/position_fix.hpp"
#include "rotorftc/sensors/rotor_speed.hpp"

namespace rotorftc::sensors {
namespace {

/// Overlapping Allan deviation of samples y (every dt) at tau = m dt.
double allan_deviation(const std::vector<double>& y, int m, double dt) {
  const std::size_t n = y.size();
  std::vector<double> theta(n + 1, 0.0);  // the integral of y
  for (std::size_t i = 0; i < n; ++i) theta[i + 1] = theta[i] + y[i] * dt;
  const auto M = static_cast<std::size_t>(m);
  const double tau = m * dt;
  double sum = 0.0;
  std::size_t count = 0;
  for (std::size_t k = 0; k + 2 * M <= n; ++k) {
    const double d = theta[k + 2 * M] - 2.0 * theta[k + M] + theta[k];
    sum += d * d;
    ++count;
  }
  return std::sqrt(sum / (2.0 * tau * tau * static_cast<double>(count)));
}

TEST(SensorStatistics, GyroAndAccelNoiseDensityFromTheAllanDeviation) {
  ImuParams p;
  p.gyro_noise_density_radps_rthz = 2e-3;
  p.accel_noise_density_mps2_rthz = 3e-2;
  Imu imu(p, 7);
  const double dt = 2e-3;
  std::vector<double> g, a;
  for (int i = 0; i < 200000; ++i) {
    const ImuSample s = imu.sample(Vec3::Zero(), Vec3(0, 0, -9.81), dt);
    g.push_back(s.gyro_B_radps.x());
    a.push_back(s.accel_B_mps2.y());
  }
  for (int m : {1, 10, 100}) {
    const double tau = m * dt;
    EXPECT_NEAR(allan_deviation(g, m, dt) * std::sqrt(tau), 2e-3, 2e-3 * 0.05) << m;
    EXPECT_NEAR(allan_deviation(a, m, dt) * std::sqrt(tau), 3e-2, 3e-2 * 0.05) << m;
  }
}

TEST(SensorStatistics, BiasRandomWalkFromTheAllanDeviation) {
  ImuParams p;
  p.gyro_bias_walk_radps2_rthz = 1e-3;  // no white noise: the reading is the walk
  const double dt = 2e-3, K = 1e-3;
  double ratio_sum = 0.0;
  const int runs = 20;
  for (int r = 0; r < runs; ++r) {
    Imu imu(p, static_cast<std::uint64_t>(100 + r));
    std::vector<double> g;
    for (int i = 0; i < 50000; ++i)
      g.push_back(imu.sample(Vec3::Zero(), Vec3::Zero(), dt).gyro_B_radps.z());
    const int m = 500;  // tau = 1 s
    ratio_sum += allan_deviation(g, m, dt) / (K * std::sqrt(m * dt / 3.0));
  }
  EXPECT_NEAR(ratio_sum / runs, 1.0, 0.1);
}

TEST(SensorStatistics, ImuSaturatesAtItsRangeAndReportsIt) {
  ImuParams p;
  p.gyro_range_radps = 34.9;
  p.accel_range_mps2 = 156.9;
  Imu imu(p, 1);
  ImuSample s = imu.sample(Vec3(50, -40, 34.0), Vec3(0, 0, -200), 2e-3);
  EXPECT_EQ(s.gyro_B_radps, Vec3(34.9, -34.9, 34.0));
  EXPECT_EQ(s.accel_B_mps2.z(), -156.9);
  EXPECT_TRUE(s.clipped);
  s = imu.sample(Vec3(34.0, 0, 0), Vec3(0, 0, -150), 2e-3);
  EXPECT_EQ(s.gyro_B_radps.x(), 34.0);
  EXPECT_FALSE(s.clipped);
}

/// The lag (in samples) at which the reading best matches the truth fed.
template <class Read>
int best_lag(const std::vector<double>& truth, Read read, int max_lag) {
  const std::vector<double> y = read(truth);
  int best = -1;
  double best_c = -1e300;
  for (int lag = 0; lag <= max_lag; ++lag) {
    double c = 0.0;
    for (std::size_t n = static_cast<std::size_t>(max_lag); n < truth.size(); ++n)
      c += y[n] * truth[n - static_cast<std::size_t>(lag)];
    if (c > best_c) {
      best_c = c;
      best = lag;
    }
  }
  return best;
}

std::vector<double> random_signal(int n) {
  math::Rng rng(3);
  std::vector<double> s;
  for (int i = 0; i < n; ++i) s.push_back(rng.normal());
  return s;
}

TEST(SensorStatistics, ImuDelayIsTheLagOfTheLargestCrossCorrelation) {
  const double period = 2e-3;
  for (double delay : {0.0, 0.002, 0.006, 0.0101}) {
    ImuSensorConfig c;
    c.period_s = period;
    c.noise.gyro_noise_density_radps_rthz = 1e-3;
    c.noise.delay_s = delay;
    ImuSensor imu(c, nullptr);
    const auto read = [&](const std::vector<double>& u) {
      model::PlantState x;
      const Vec3 f(0, 0, -9.81);
      SensorFrame frame;
      imu.reset(1, Truth{0.0, x, f}, &frame);
      std::vector<double> y;
      for (std::size_t n = 0; n < u.size(); ++n) {
        x.omega_B_radps = Vec3(u[n], 0, 0);
        imu.sample(Truth{static_cast<double>(n) * period, x, f}, &frame);
        y.push_back(frame.imu.gyro_B_radps.x());
      }
      return y;
    };
    // Delivered at the first control step at or after the delay: ceil(delay / period) samples.
    EXPECT_EQ(best_lag(random_signal(4000), read, 10),
              static_cast<int>(std::ceil(delay / period - 1e-6)))
        << delay;
  }
}

TEST(SensorStatistics, RotorTelemetryDelayIsTheLagOfTheLargestCrossCorrelation) {
  const double period = 2e-3;
  RotorSpeedParams p;
  p.rate_hz = 500;
  p.delay_s = 0.004;
  p.noise_rpm = 0.5;
  RotorSpeedSensor sensor(p, period);
  const auto read = [&](const std::vector<double>& u) {
    model::PlantState x;
    x.rotor_speed_rpm = RotorVector::Zero(4);
    const Vec3 f(0, 0, -9.81);
    SensorFrame frame;
    sensor.reset(1, Truth{0.0, x, f}, &frame);
    std::vector<double> y;
    for (std::size_t n = 0; n < u.size(); ++n) {
      x.rotor_speed_rpm[2] = u[n];
      sensor.sample(Truth{static_cast<double>(n) * period, x, f}, &frame);
      y.push_back(frame.rotor_speed_rpm[2]);
    }
    return y;
  };
  EXPECT_EQ(best_lag(random_signal(4000), read, 10), 2);
}

TEST(SensorStatistics, PositionFixRateNoiseDelayAndOutage) {
  PositionFixParams p;
  p.source = FixSource::kGps;  // 10 Hz, 0.3 m / 0.5 m, 0.1 m/s, 100 ms
  p.outage_start_s = 20.0;
  p.outage_duration_s = 2.0;
  PositionFixSensor gps(p, 2e-3);
  model::PlantState x;
  const Vec3 f(0, 0, -9.81);
  SensorFrame frame;
  gps.reset(5, Truth{0.0, x, f}, &frame);
  long last = 0;
  double sx = 0, sz = 0, svx = 0;
  int n = 0, in_outage = 0;
  for (int k = 0; k <= 50000; ++k) {  // 100 s
    const double t = k * 2e-3;
    x.p_W_m = Vec3(t, 0, 0);  // the fix must be the position of its own time
    gps.sample(Truth{t, x, f}, &frame);
    if (frame.fix_count == last) continue;
    last = frame.fix_count;
    EXPECT_NEAR(t - frame.fix_t_s, 0.1, 1e-9);
    if (frame.fix_t_s >= 20.0 && frame.fix_t_s < 22.0) ++in_outage;
    const double ex = frame.fix_p_W_m.x() - frame.fix_t_s, ez = frame.fix_p_W_m.z();
    sx += ex * ex;
    sz += ez * ez;
    svx += frame.fix_v_W_mps.x() * frame.fix_v_W_mps.x();
    ++n;
  }
  EXPECT_EQ(in_outage, 0);
  EXPECT_NEAR(n, 10 * 98, 2);  // 10 Hz for 100 s less 2 s of outage
  EXPECT_NEAR(std::sqrt(sx / n), 0.3, 0.3 * 0.08);
  EXPECT_NEAR(std::sqrt(sz / n), 0.5, 0.5 * 0.08);
  EXPECT_NEAR(std::sqrt(svx / n), 0.1, 0.1 * 0.08);
}

TEST(SensorStatistics, LeverArmIsTheCentripetalAndTangentialAcceleration) {
  ImuSensorConfig c;
  c.period_s = 2e-3;
  c.noise.position_m = Vec3(0.03, 0.0, 0.0);
  ImuSensor imu(c, nullptr);
  model::PlantState x;
  const Vec3 f(0, 0, -9.81);
  SensorFrame frame;
  // Constant yaw rate 20 rad/s: a point 3 cm forward is accelerated towards the axis by
  // omega^2 r = 12 m/s^2 (the accelerometer senses it as -12 m/s^2 on x).
  x.omega_B_radps = Vec3(0, 0, 20);
  imu.reset(1, Truth{0.0, x, f}, &frame);
  imu.sample(Truth{2e-3, x, f}, &frame);
  EXPECT_NEAR(frame.imu.accel_B_mps2.x(), -400.0 * 0.03, 1e-12);
  EXPECT_NEAR(frame.imu.accel_B_mps2.y(), 0.0, 1e-12);
  // Spinning up at 100 rad/s^2 about z: the tangential acceleration alpha r along +y.
  for (int k = 2; k < 6; ++k) {
    x.omega_B_radps = Vec3(0, 0, 20 + 100 * (k - 1) * 2e-3);
    imu.sample(Truth{k * 2e-3, x, f}, &frame);
    const double w = x.omega_B_radps.z();
    EXPECT_NEAR(frame.imu.accel_B_mps2.x(), -w * w * 0.03, 1e-9);
    EXPECT_NEAR(frame.imu.accel_B_mps2.y(), 100.0 * 0.03, 1e-9);
  }
}

}  // namespace
}  // namespace rotorftc::sensors
