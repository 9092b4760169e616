#pragma once
// estimator.type = complementary: an attitude and rate filter of the kind flown on spinning
// quadrotors (Mahony et al. 2008; Sun et al. 2021 flew one through a complete rotor loss).
// Attitude: the gyro (less its estimated bias) integrated by the exponential map, corrected
// towards the accelerometer's gravity direction (roll, pitch) and the magnetometer's field
// (yaw, when fitted), with an integral term as gyro bias. The accelerometer is first corrected
// for the lever arm, f_cm = f_imu - omega x (omega x r), and its correction is off above
// estimator.complementary.spin_rate_radps, where even the corrected specific force is dominated
// by the thrust rather than gravity's direction. Position and velocity: the lever-arm
// corrected accelerometer rotated to NED, integrated, and pulled towards the position fix by
// position_gain and velocity_gain; a delayed fix is compared with the position of its own time
// (a ring of past positions) and the residual applied now. docs/sensing.md.
#include <array>

#include "rotorftc/estimation/estimator.hpp"
#include "rotorftc/estimation/params.hpp"
#include "rotorftc/sensors/imu.hpp"
#include "rotorftc/sensors/magnetometer.hpp"

namespace rotorftc::estimation {

class ComplementaryEstimator final : public Estimator {
 public:
  static constexpr int kHistory = 256;
  ComplementaryEstimator(const ComplementaryParams& params, const sensors::ImuParams& imu,
                         const sensors::MagParams& mag, double gravity_mps2);
  const char* name() const override { return "complementary"; }
  void reset(const EstimatorInput& in, StateEstimate* out) override;
  void update(const EstimatorInput& in, StateEstimate* out) override;

 private:
  void propagate(const sensors::SensorFrame& f, double dt);
  void correct_position(const sensors::SensorFrame& f);
  void write(StateEstimate* out) const;

  ComplementaryParams p_;
  Vec3 r_;  // IMU position
  sensors::MagParams mag_;
  double g_;
  Quat q_ = Quat::Identity();
  Vec3 p_W_ = Vec3::Zero(), v_W_ = Vec3::Zero(), bias_ = Vec3::Zero(), omega_ = Vec3::Zero();
  Vec3 accel_ = Vec3::Zero();
  double t_s_ = 0.0, last_fix_t_s_ = 0.0;
  long imu_seen_ = 0, fix_seen_ = 0;
  std::array<double, kHistory> hist_t_{};
  std::array<Vec3, kHistory> hist_p_{};
  int head_ = 0, count_ = 0;
};

}  // namespace rotorftc::estimation
