#pragma once
// The estimators' settings (estimator.ekf.*, estimator.complementary.*). Both read the noise of
// the sensors they fuse from the sensors' own keys (sensors.*): the filters are tuned to the
// sensors fitted, these keys set only what the sensors do not say. docs/sensing.md.
#include "rotorftc/param/schema.hpp"

namespace rotorftc::estimation {

struct EkfParams {
  double initial_position_sigma_m = 0.01;
  double initial_velocity_sigma_mps = 0.01;
  double initial_attitude_sigma_rad = 0.01;
  double initial_gyro_bias_sigma_radps = 0.005;
  double initial_accel_bias_sigma_mps2 = 0.05;
  // Bias process noise when the IMU's own walk is smaller (a filter whose biases never move
  // stops estimating them).
  double min_gyro_bias_walk_radps2_rthz = 1e-5;
  double min_accel_bias_walk_mps3_rthz = 1e-4;
  double process_noise_scale = 1.0;  // on the IMU's white-noise densities

  template <class V>
  static void fields(V& v) {
    using param::Range;
    using P = EkfParams;
    v.number("initial_position_sigma_m", &P::initial_position_sigma_m, "m",
             Range::open_closed(0, 1e3), "initial position standard deviation");
    v.number("initial_velocity_sigma_mps", &P::initial_velocity_sigma_mps, "m/s",
             Range::open_closed(0, 1e3), "initial velocity standard deviation");
    v.number("initial_attitude_sigma_rad", &P::initial_attitude_sigma_rad, "rad",
             Range::open_closed(0, 3), "initial attitude standard deviation (each axis)");
    v.number("initial_gyro_bias_sigma_radps", &P::initial_gyro_bias_sigma_radps, "rad/s",
             Range::open_closed(0, 10), "initial gyro bias standard deviation");
    v.number("initial_accel_bias_sigma_mps2", &P::initial_accel_bias_sigma_mps2, "m/s^2",
             Range::open_closed(0, 10), "initial accelerometer bias standard deviation");
    v.number("min_gyro_bias_walk_radps2_rthz", &P::min_gyro_bias_walk_radps2_rthz,
             "rad/s^2/sqrt(Hz)", Range::closed(0, 1),
             "gyro bias process noise, at least (the IMU's bias walk when larger)");
    v.number("min_accel_bias_walk_mps3_rthz", &P::min_accel_bias_walk_mps3_rthz,
             "m/s^3/sqrt(Hz)", Range::closed(0, 10),
             "accelerometer bias process noise, at least (the IMU's bias walk when larger)");
    v.number("process_noise_scale", &P::process_noise_scale, "", Range::open_closed(0, 1e3),
             "factor on the IMU's white-noise densities as the filter's process noise");
  }
};

struct ComplementaryParams {
  // 1/s, accelerometer correction of roll and pitch. Low: a multirotor's specific force is along
  // its thrust, so the accelerometer's "gravity direction" is off by the tilt of every
  // acceleration; at 2 /s the helix's 0.5 m/s^2 turn pulls the estimate to the thrust axis and
  // the flight crashes (docs/sensing.md).
  double tilt_gain = 0.1;
  double yaw_gain = 1.0;          // 1/s, magnetometer correction of yaw
  double bias_gain = 0.05;        // 1/s^2, integral (gyro bias) of the corrections
  double spin_rate_radps = 10.0;  // no accelerometer correction above this rate
  double position_gain = 4.0;     // 1/s, position fix into position
  double velocity_gain = 4.0;     // 1/s^2, position fix into velocity

  template <class V>
  static void fields(V& v) {
    using param::Range;
    using P = ComplementaryParams;
    v.number("tilt_gain", &P::tilt_gain, "1/s", Range::closed(0, 100),
             "accelerometer (gravity direction) correction of roll and pitch");
    v.number("yaw_gain", &P::yaw_gain, "1/s", Range::closed(0, 100),
             "magnetometer correction of yaw (when sensors.mag is fitted)");
    v.number("bias_gain", &P::bias_gain, "1/s^2", Range::closed(0, 100),
             "integral of the attitude corrections: the gyro bias estimate");
    v.number("spin_rate_radps", &P::spin_rate_radps, "rad/s", Range::open_closed(0, 1e3),
             "above this body rate the accelerometer does not correct the tilt (the lever-arm "
             "corrected specific force is no longer near gravity's direction)");
    v.number("position_gain", &P::position_gain, "1/s", Range::closed(0, 1e3),
             "position fix residual into the position");
    v.number("velocity_gain", &P::velocity_gain, "1/s^2", Range::closed(0, 1e3),
             "position fix residual into the velocity");
  }
};

struct EstimatorParams {
  EkfParams ekf;
  ComplementaryParams complementary;

  template <class V>
  static void fields(V& v) {
    v.section("ekf", &EstimatorParams::ekf);
    v.section("complementary", &EstimatorParams::complementary);
  }
};

}  // namespace rotorftc::estimation
