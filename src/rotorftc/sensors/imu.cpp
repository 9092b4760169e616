// Gyroscope and accelerometer: truth + constant bias + white noise (Kalibr noise-density
// convention, docs/environment.md).
#include "rotorftc/sensors/imu.hpp"
#include "rotorftc/math/require.hpp"

#include <cmath>

namespace rotorftc::sensors {
namespace {

std::uint64_t stream_seed(std::uint64_t seed, math::Stream stream) {
  return math::derive_seed(seed, static_cast<std::uint64_t>(stream));
}

}  // namespace

Imu::Imu(const ImuParams& params, std::uint64_t seed)
    : params_(params),
      gyro_rng_(stream_seed(seed, math::Stream::kGyro)),
      accel_rng_(stream_seed(seed, math::Stream::kAccel)) {
  params_.validate();
}

void Imu::reset(std::uint64_t seed) {
  gyro_rng_.reseed(stream_seed(seed, math::Stream::kGyro));
  accel_rng_.reseed(stream_seed(seed, math::Stream::kAccel));
}

ImuSample Imu::sample(const Vec3& omega_B_radps, const Vec3& specific_force_B_mps2,
                      double dt_sample_s) {
  ImuSample s;
  s.gyro_B_radps = omega_B_radps + params_.gyro_bias_radps;
  s.accel_B_mps2 = specific_force_B_mps2 + params_.accel_bias_mps2;
  if (!(dt_sample_s > 0.0 && std::isfinite(dt_sample_s))) return s;

  if (dt_sample_s != cached_dt_s_) {
    // Per-sample sigma of white noise with density N sampled every dt: N / sqrt(dt).
    const double inv_sqrt_dt = 1.0 / std::sqrt(dt_sample_s);
    gyro_sigma_radps_ = params_.gyro_noise_density_radps_rthz * inv_sqrt_dt;
    accel_sigma_mps2_ = params_.accel_noise_density_mps2_rthz * inv_sqrt_dt;
    cached_dt_s_ = dt_sample_s;
  }
  if (gyro_sigma_radps_ > 0.0)
    for (int i = 0; i < 3; ++i) s.gyro_B_radps[i] += gyro_sigma_radps_ * gyro_rng_.normal();
  if (accel_sigma_mps2_ > 0.0)
    for (int i = 0; i < 3; ++i) s.accel_B_mps2[i] += accel_sigma_mps2_ * accel_rng_.normal();
  return s;
}

}  // namespace rotorftc::sensors
