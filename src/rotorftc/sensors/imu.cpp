// Gyroscope and accelerometer: truth + bias (constant + random walk) + white noise (Kalibr
// noise-density convention, docs/environment.md), saturated at the measurement range.
#include "rotorftc/sensors/imu.hpp"
#include "rotorftc/math/require.hpp"

#include <cmath>

namespace rotorftc::sensors {
namespace {

std::uint64_t stream_seed(std::uint64_t seed, math::Stream stream) {
  return math::derive_seed(seed, static_cast<std::uint64_t>(stream));
}

/// Saturates each axis at +-range; true when one did.
bool saturate(Vec3* v, double range) {
  bool clipped = false;
  for (int i = 0; i < 3; ++i) {
    double& a = (*v)[i];
    if (a > range) {
      a = range;
      clipped = true;
    } else if (a < -range) {
      a = -range;
      clipped = true;
    }
  }
  return clipped;
}

}  // namespace

Imu::Imu(const ImuParams& params, std::uint64_t seed) : params_(params) {
  params_.validate();
  reset(seed);
}

void Imu::reset(std::uint64_t seed) {
  gyro_rng_.reseed(stream_seed(seed, math::Stream::kGyro));
  accel_rng_.reseed(stream_seed(seed, math::Stream::kAccel));
  gyro_walk_rng_.reseed(stream_seed(seed, math::Stream::kGyroWalk));
  accel_walk_rng_.reseed(stream_seed(seed, math::Stream::kAccelWalk));
  gyro_walk_radps_ = accel_walk_mps2_ = Vec3::Zero();
}

ImuSample Imu::sample(const Vec3& omega_B_radps, const Vec3& specific_force_B_mps2,
                      double dt_sample_s) {
  ImuSample s;
  s.gyro_B_radps = omega_B_radps + params_.gyro_bias_radps + gyro_walk_radps_;
  s.accel_B_mps2 = specific_force_B_mps2 + params_.accel_bias_mps2 + accel_walk_mps2_;
  if (dt_sample_s > 0.0 && std::isfinite(dt_sample_s)) {
    if (dt_sample_s != cached_dt_s_) {
      // Per-sample sigma of white noise with density N sampled every dt: N / sqrt(dt); a
      // random walk of density K moves K sqrt(dt) per sample.
      const double sqrt_dt = std::sqrt(dt_sample_s);
      const double inv_sqrt_dt = 1.0 / sqrt_dt;
      gyro_sigma_radps_ = params_.gyro_noise_density_radps_rthz * inv_sqrt_dt;
      accel_sigma_mps2_ = params_.accel_noise_density_mps2_rthz * inv_sqrt_dt;
      gyro_walk_sigma_ = params_.gyro_bias_walk_radps2_rthz * sqrt_dt;
      accel_walk_sigma_ = params_.accel_bias_walk_mps3_rthz * sqrt_dt;
      cached_dt_s_ = dt_sample_s;
    }
    if (gyro_sigma_radps_ > 0.0)
      for (int i = 0; i < 3; ++i) s.gyro_B_radps[i] += gyro_sigma_radps_ * gyro_rng_.normal();
    if (accel_sigma_mps2_ > 0.0)
      for (int i = 0; i < 3; ++i) s.accel_B_mps2[i] += accel_sigma_mps2_ * accel_rng_.normal();
    if (gyro_walk_sigma_ > 0.0)
      for (int i = 0; i < 3; ++i) gyro_walk_radps_[i] += gyro_walk_sigma_ * gyro_walk_rng_.normal();
    if (accel_walk_sigma_ > 0.0)
      for (int i = 0; i < 3; ++i)
        accel_walk_mps2_[i] += accel_walk_sigma_ * accel_walk_rng_.normal();
  }
  const bool g = saturate(&s.gyro_B_radps, params_.gyro_range_radps);
  const bool a = saturate(&s.accel_B_mps2, params_.accel_range_mps2);
  s.clipped = g || a;
  return s;
}

}  // namespace rotorftc::sensors
