#pragma once
// estimator.type = truth: the true state passed through (a perfect estimator), as rotorftc has
// always flown: position, velocity, attitude and rates exact at every control step.
#include "rotorftc/estimation/estimator.hpp"

namespace rotorftc::estimation {

class TruthEstimator final : public Estimator {
 public:
  /// imu_position_m: where the IMU sits (body, from the centre of mass); its accelerometer is
  /// passed on moved to the centre of mass with the IMU's own gyro (specific_force_at_com).
  explicit TruthEstimator(const Vec3& imu_position_m = Vec3::Zero())
      : imu_position_m_(imu_position_m) {}
  const char* name() const override { return "truth"; }
  void reset(const EstimatorInput& in, StateEstimate* out) override { update(in, out); }
  void update(const EstimatorInput& in, StateEstimate* out) override;

 private:
  Vec3 imu_position_m_;
};

}  // namespace rotorftc::estimation
