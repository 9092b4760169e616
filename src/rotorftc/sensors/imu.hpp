#pragma once
// Inertial sensors: gyroscope and accelerometer with white noise, a constant bias, a bias random
// walk and a measurement range (the reading saturates there). The IMU as a stage of the sensor
// chain (rate, delay, lever arm, faults) is ImuSensor (imu_sensor.hpp); docs/sensing.md.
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
  // Bias random walk (Kalibr's "random walk"): the bias changes by density * sqrt(dt) * N(0, 1)
  // per sample. 0: constant bias.
  double gyro_bias_walk_radps2_rthz = 0.0;  // rad/s^2/sqrt(Hz)
  double accel_bias_walk_mps3_rthz = 0.0;   // m/s^3/sqrt(Hz)
  // Measurement range per axis: a reading beyond it reads the range (and the sample is marked
  // clipped). Unlimited here; a scenario's IMU has 2000 deg/s and 16 g (default_imu()).
  double gyro_range_radps = param::kInf;
  double accel_range_mps2 = param::kInf;
  // The IMU stage (imu_sensor.hpp): sampling rate (0: every control step), delay, lever arm.
  double rate_hz = 0.0;
  double delay_s = 0.0;
  Vec3 position_m = Vec3::Zero();  // IMU position on the body, from the centre of mass (FRD)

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
    v.number("gyro.bias_walk_radps2_rthz", &P::gyro_bias_walk_radps2_rthz, "rad/s^2/sqrt(Hz)",
             Range::closed_open(0, 10),
             "gyro bias random walk: the bias steps by density * sqrt(dt) * N(0, 1) per sample");
    v.number("accel.bias_walk_mps3_rthz", &P::accel_bias_walk_mps3_rthz, "m/s^3/sqrt(Hz)",
             Range::closed_open(0, 10), "accelerometer bias random walk (as the gyro's)");
    v.number("gyro.range_radps", &P::gyro_range_radps, "rad/s", Range::open_closed(0, param::kInf),
             "gyro range per axis (34.9 = 2000 deg/s): a reading beyond it reads the range and "
             "the sample counts as clipped (metrics.json imu_clipped_fraction)");
    v.number("accel.range_mps2", &P::accel_range_mps2, "m/s^2", Range::open_closed(0, param::kInf),
             "accelerometer range per axis (156.9 = 16 g), saturating as the gyro's");
    v.number("imu.rate_hz", &P::rate_hz, "Hz", Range::closed(0, 1e5),
             "IMU sampling rate, at most the control rate (the IMU is read at control steps); "
             "0: one sample per control step");
    v.number("imu.delay_s", &P::delay_s, "s", Range::closed(0, 0.5),
             "gyro and accelerometer delivered this late (at the first control step at or after "
             "the sample time + delay); adds to model_error.gyro_delay_steps");
    v.vec3("imu.position_m", &P::position_m, "m", Range::closed(-2, 2),
           "the IMU's position on the body from the centre of mass (FRD): the accelerometer "
           "senses omega x (omega x r) + omega_dot x r more");
  }
  void validate() const { param::check_fields(*this); }
};

struct ImuSample {
  Vec3 gyro_B_radps = Vec3::Zero();
  Vec3 accel_B_mps2 = Vec3::Zero();  // specific force, body FRD
  bool clipped = false;              // some axis read its range (saturated)
};

class Imu {
 public:
  /// seed is a master seed: the gyro draws from derive_seed(seed, Stream::kGyro), the
  /// accelerometer from derive_seed(seed, Stream::kAccel). Throws if params.validate() does.
  Imu(const ImuParams& params, std::uint64_t seed);
  void reset(std::uint64_t seed);
  /// One sample, taken every dt_sample_s seconds: truth + bias + white noise of per-sample sigma
  /// density / sqrt(dt_sample_s), saturated at the ranges; the bias then walks by its density
  /// * sqrt(dt_sample_s). Allocates nothing, never throws; a dt_sample_s that is not finite and
  /// > 0 gives truth + bias (noise and walk omitted). The walk's streams are Stream::kGyroWalk,
  /// kAccelWalk, drawn only when the walk is on.
  ImuSample sample(const Vec3& omega_B_radps, const Vec3& specific_force_B_mps2,
                   double dt_sample_s);
  const ImuParams& params() const { return params_; }

 private:
  ImuParams params_;
  math::Rng gyro_rng_, accel_rng_, gyro_walk_rng_, accel_walk_rng_;
  Vec3 gyro_walk_radps_ = Vec3::Zero();  // the walked part of the bias
  Vec3 accel_walk_mps2_ = Vec3::Zero();
  double cached_dt_s_ = 0.0;       // dt of the cached per-sample sigmas
  double gyro_sigma_radps_ = 0.0;  // per-sample sigma at cached_dt_s_
  double accel_sigma_mps2_ = 0.0;
  double gyro_walk_sigma_ = 0.0;   // per-sample bias step sigma at cached_dt_s_
  double accel_walk_sigma_ = 0.0;
};

}  // namespace rotorftc::sensors
