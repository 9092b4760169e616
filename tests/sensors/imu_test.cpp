// IMU: truth + bias + white noise of per-sample sigma density / sqrt(dt) (Kalibr convention).
#include "rotorftc/sensors/imu.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <new>
#include <stdexcept>
#include <string>
#include <vector>

#include "../support/allocation_counter.hpp"

using rotorftc::testing::g_allocations;

namespace rotorftc::sensors {
namespace {

constexpr std::uint64_t kSeed = 77;
constexpr double kDt = 0.001;  // 1 kHz IMU
constexpr int kN = 200000;
const Vec3 kOmega(0.3, -0.2, 1.1);
const Vec3 kForce(0.5, -0.4, -9.81);

ImuParams noisy() {
  ImuParams p;
  p.gyro_noise_density_radps_rthz = 2e-3;
  p.gyro_bias_radps = Vec3(0.01, -0.02, 0.005);
  p.accel_noise_density_mps2_rthz = 2e-2;
  p.accel_bias_mps2 = Vec3(-0.1, 0.05, 0.2);
  return p;
}

struct Moments {
  Vec3 mean = Vec3::Zero();
  Vec3 std = Vec3::Zero();
  Vec3 lag1 = Vec3::Zero();  // lag-1 autocorrelation of the error
};

// Moments of (measurement - truth) over kN samples.
template <class Pick>
Moments moments(Imu& imu, Pick pick, const Vec3& truth) {
  std::vector<Vec3> err(static_cast<std::size_t>(kN));
  for (auto& e : err) e = pick(imu.sample(kOmega, kForce, kDt)) - truth;
  Moments m;
  for (const auto& e : err) m.mean += e;
  m.mean /= static_cast<double>(kN);
  Vec3 var = Vec3::Zero(), cov1 = Vec3::Zero();
  for (std::size_t i = 0; i < err.size(); ++i) {
    const Vec3 d = err[i] - m.mean;
    var += d.cwiseProduct(d);
    if (i > 0) cov1 += d.cwiseProduct(err[i - 1] - m.mean);
  }
  const double n = static_cast<double>(kN);
  m.std = (var / n).cwiseSqrt();
  m.lag1 = (cov1 / (n - 1.0)).cwiseQuotient(var / n);
  return m;
}

// Tolerances for kN = 2e5 independent samples: the mean's standard error is sigma / sqrt(N)
// (5 of them allowed); the sample std's relative standard error is 1 / sqrt(2N) = 0.16% (1%
// allowed, > 6 standard errors); a white sequence's lag-1 autocorrelation has standard error
// 1 / sqrt(N) = 0.0022 (0.011 allowed).
constexpr double kMeanSigmas = 5.0;
constexpr double kStdRelTol = 0.01;
const double kLag1Tol = 5.0 / std::sqrt(static_cast<double>(kN));

void expect_white(const Moments& m, const Vec3& bias, double sigma) {
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(m.mean[i], bias[i], kMeanSigmas * sigma / std::sqrt(static_cast<double>(kN))) << i;
    EXPECT_NEAR(m.std[i] / sigma, 1.0, kStdRelTol) << i;
    EXPECT_NEAR(m.lag1[i], 0.0, kLag1Tol) << i;
  }
}

TEST(Imu, GyroMeanIsTheBiasAndStdIsDensityOverRootDt) {
  const ImuParams p = noisy();
  Imu imu(p, kSeed);
  const Moments m = moments(
      imu, [](const ImuSample& s) { return s.gyro_B_radps; }, kOmega);
  expect_white(m, p.gyro_bias_radps, p.gyro_noise_density_radps_rthz / std::sqrt(kDt));
}

TEST(Imu, AccelMeanIsTheBiasAndStdIsDensityOverRootDt) {
  const ImuParams p = noisy();
  Imu imu(p, kSeed);
  const Moments m = moments(
      imu, [](const ImuSample& s) { return s.accel_B_mps2; }, kForce);
  expect_white(m, p.accel_bias_mps2, p.accel_noise_density_mps2_rthz / std::sqrt(kDt));
}

TEST(Imu, NoiseScalesWithTheSamplePeriod) {
  // Same density sampled 4x slower: per-sample sigma halves (also after the period changes).
  const ImuParams p = noisy();
  Imu imu(p, kSeed);
  for (int i = 0; i < 10; ++i) imu.sample(kOmega, kForce, kDt);
  constexpr double kSlowDt = 4.0 * kDt;
  double sum2 = 0.0;
  for (int i = 0; i < kN; ++i) {
    const double e =
        imu.sample(kOmega, kForce, kSlowDt).gyro_B_radps.x() - kOmega.x() - p.gyro_bias_radps.x();
    sum2 += e * e;
  }
  const double sigma = p.gyro_noise_density_radps_rthz / std::sqrt(kSlowDt);
  EXPECT_NEAR(std::sqrt(sum2 / static_cast<double>(kN)) / sigma, 1.0, kStdRelTol);
}

TEST(Imu, ZeroDensityGivesExactlyTruthPlusBias) {
  ImuParams p = noisy();
  p.gyro_noise_density_radps_rthz = 0.0;
  p.accel_noise_density_mps2_rthz = 0.0;
  Imu imu(p, kSeed);
  for (int i = 0; i < 100; ++i) {
    const ImuSample s = imu.sample(kOmega, kForce, kDt);
    ASSERT_EQ(s.gyro_B_radps, Vec3(kOmega + p.gyro_bias_radps));
    ASSERT_EQ(s.accel_B_mps2, Vec3(kForce + p.accel_bias_mps2));
  }
}

TEST(Imu, GyroAndAccelDrawFromTheirDerivedStreams) {
  const ImuParams p = noisy();
  Imu imu(p, kSeed);
  math::Rng gyro(math::derive_seed(kSeed, static_cast<std::uint64_t>(math::Stream::kGyro)));
  math::Rng accel(math::derive_seed(kSeed, static_cast<std::uint64_t>(math::Stream::kAccel)));
  const double sg = p.gyro_noise_density_radps_rthz / std::sqrt(kDt);
  const double sa = p.accel_noise_density_mps2_rthz / std::sqrt(kDt);
  for (int k = 0; k < 100; ++k) {
    const ImuSample s = imu.sample(kOmega, kForce, kDt);
    for (int i = 0; i < 3; ++i) {
      EXPECT_DOUBLE_EQ(s.gyro_B_radps[i], kOmega[i] + p.gyro_bias_radps[i] + sg * gyro.normal());
      EXPECT_DOUBLE_EQ(s.accel_B_mps2[i], kForce[i] + p.accel_bias_mps2[i] + sa * accel.normal());
    }
  }
}

TEST(Imu, GyroSequenceDoesNotDependOnTheAccelSettings) {
  ImuParams quiet_accel = noisy();
  quiet_accel.accel_noise_density_mps2_rthz = 0.0;
  Imu a(noisy(), kSeed), b(quiet_accel, kSeed);
  for (int k = 0; k < 1000; ++k)
    ASSERT_EQ(a.sample(kOmega, kForce, kDt).gyro_B_radps,
              b.sample(kOmega, kForce, kDt).gyro_B_radps);
}

TEST(Imu, SameSeedRepeatsDifferentSeedDiffersResetRestarts) {
  Imu a(noisy(), kSeed), b(noisy(), kSeed), c(noisy(), kSeed + 1);
  std::vector<ImuSample> first;
  first.reserve(500);
  bool differs = false;
  for (int k = 0; k < 500; ++k) {
    const ImuSample sa = a.sample(kOmega, kForce, kDt);
    const ImuSample sb = b.sample(kOmega, kForce, kDt);
    const ImuSample sc = c.sample(kOmega, kForce, kDt);
    ASSERT_EQ(sa.gyro_B_radps, sb.gyro_B_radps);
    ASSERT_EQ(sa.accel_B_mps2, sb.accel_B_mps2);
    differs = differs || sa.gyro_B_radps != sc.gyro_B_radps;
    first.push_back(sa);
  }
  EXPECT_TRUE(differs);
  a.reset(kSeed);
  for (const ImuSample& f : first) {
    const ImuSample s = a.sample(kOmega, kForce, kDt);
    ASSERT_EQ(s.gyro_B_radps, f.gyro_B_radps);
    ASSERT_EQ(s.accel_B_mps2, f.accel_B_mps2);
  }
}

TEST(Imu, InvalidSamplePeriodOmitsNoiseWithoutThrowing) {
  Imu imu(noisy(), kSeed);
  for (double dt : {0.0, -1.0, std::nan("")}) {
    ImuSample s;
    EXPECT_NO_THROW(s = imu.sample(kOmega, kForce, dt));
    EXPECT_EQ(s.gyro_B_radps, Vec3(kOmega + noisy().gyro_bias_radps));
  }
}

TEST(Imu, SampleAllocatesNothing) {
  Imu imu(noisy(), kSeed);
  Vec3 sum = Vec3::Zero();
  const long before = g_allocations.load();
  for (int k = 0; k < 5000; ++k) sum += imu.sample(kOmega, kForce, kDt).gyro_B_radps;
  EXPECT_EQ(g_allocations.load(), before);
  EXPECT_TRUE(sum.allFinite());
}

void expect_rejected(const ImuParams& p, const std::string& message_start) {
  try {
    p.validate();
    ADD_FAILURE() << "accepted; expected: " << message_start;
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).rfind(message_start, 0), 0u) << e.what();
  }
}

TEST(ImuParams, ValidateNamesTheOffendingField) {
  EXPECT_NO_THROW(ImuParams().validate());
  EXPECT_NO_THROW(noisy().validate());
  ImuParams p;
  p.gyro_noise_density_radps_rthz = -1e-3;
  expect_rejected(
      p, "gyro.noise_density_radps_rthz = -0.001: expected a number in [0, 10) rad/s/sqrt(Hz)");
  p = ImuParams();
  p.accel_noise_density_mps2_rthz = 10.0;
  expect_rejected(p, "accel.noise_density_mps2_rthz = 10: expected");
  p = ImuParams();
  p.gyro_noise_density_radps_rthz = std::nan("");
  expect_rejected(p, "gyro.noise_density_radps_rthz = nan: expected");
  p = ImuParams();
  p.gyro_bias_radps.y() = 12.0;
  expect_rejected(p, "gyro.bias_radps[1] = 12: expected");
  p = ImuParams();
  p.accel_bias_mps2.z() = std::nan("");
  expect_rejected(p, "accel.bias_mps2[2] = nan: expected");
  p = ImuParams();
  p.gyro_noise_density_radps_rthz = -1.0;
  EXPECT_THROW((void)Imu(p, kSeed), std::invalid_argument);
}

}  // namespace
}  // namespace rotorftc::sensors
