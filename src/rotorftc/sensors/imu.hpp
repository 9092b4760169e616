#pragma once
// Inertial sensors: gyroscope and accelerometer with white noise and a constant bias. The IMU
// as a stage of the sensor chain (rate, delay, faults) is ImuSensor (imu_sensor.hpp).
#include <cstdint>

#include "rotorftc/math/random.hpp"
#include "rotorftc/math/types.hpp"
#include "rotorftc/param/schema.hpp"

namespace rotorftc::sensors {

struct ImuParams {
  // White noise given as a noise density; per sample sigma = density / sqrt(dt_sample).
  double gyro_noise_density_radps_rthz = 0.0;  // rad/s/sqrt(Hz)
  Vec3 gyro_bias_radps = Vec3::Zero();
  double accel_noise_density_mps2_rthz = 0.0;  // m/s^2/sqrt(Hz)
  Vec3 accel_bias_mps2 = Vec3::Zero();

  template <class V>
  static void fields(V& v) {
    using param::Range;
    using P = ImuParams;
    v.number("gyro.noise_density_radps_rthz", &P::gyro_noise_density_radps_rthz, "rad/s/sqrt(Hz)",
             Range::closed_open(0, 10),
             "gyro white noise density (sigma per sample = density / sqrt(dt))");
    v.vec3("gyro.bias_radps", &P::gyro_bias_radps, "rad/s", Range::open(-10, 10),
           "constant gyro bias");
    v.number("accel.noise_density_mps2_rthz", &P::accel_noise_density_mps2_rthz, "m/s^2/sqrt(Hz)",
             Range::closed_open(0, 10), "accelerometer white noise density");
    v.vec3("accel.bias_mps2", &P::accel_bias_mps2, "m/s^2", Range::open(-10, 10),
           "constant accelerometer bias");
  }
  void validate() const { param::check_fields(*this); }
};

struct ImuSample {
  Vec3 gyro_B_radps = Vec3::Zero();
  Vec3 accel_B_mps2 = Vec3::Zero();  // specific force, body FRD
};

class Imu {
 public:
  /// seed is a master seed: the gyro draws from derive_seed(seed, Stream::kGyro), the
  /// accelerometer from derive_seed(seed, Stream::kAccel). Throws if params.validate() does.
  Imu(const ImuParams& params, std::uint64_t seed);
  void reset(std::uint64_t seed);
  /// One sample, taken every dt_sample_s seconds: truth + bias + white noise of per-sample sigma
  /// density / sqrt(dt_sample_s). Allocates nothing, never throws; a dt_sample_s that is not
  /// finite and > 0 gives truth + bias (noise omitted).
  ImuSample sample(const Vec3& omega_B_radps, const Vec3& specific_force_B_mps2,
                   double dt_sample_s);
  const ImuParams& params() const { return params_; }

 private:
  ImuParams params_;
  math::Rng gyro_rng_, accel_rng_;
  double cached_dt_s_ = 0.0;       // dt of the cached per-sample sigmas
  double gyro_sigma_radps_ = 0.0;  // per-sample sigma at cached_dt_s_
  double accel_sigma_mps2_ = 0.0;
};

}  // namespace rotorftc::sensors
