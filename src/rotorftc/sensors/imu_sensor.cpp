#include "rotorftc/sensors/imu_sensor.hpp"

#include <stdexcept>
#include <string>

namespace rotorftc::sensors {

ImuSensor::ImuSensor(const ImuSensorConfig& config, const model::FaultSchedule* faults)
    : config_(config), imu_(config.noise, 0), clock_(config.period_s), faults_(faults) {
  if (config_.gyro_delay_samples < 0 ||
      config_.gyro_delay_samples > ImuSensorConfig::kMaxDelaySamples)
    throw std::invalid_argument("gyro_delay_steps = " + std::to_string(config_.gyro_delay_samples) +
                                ": expected 0 to " +
                                std::to_string(ImuSensorConfig::kMaxDelaySamples));
  if (!(config_.period_s > 0.0))
    throw std::invalid_argument("imu period_s = " + std::to_string(config_.period_s) +
                                ": expected a positive sampling period (s)");
}

void ImuSensor::reset(std::uint64_t seed, const Truth& truth, SensorFrame* frame) {
  imu_.reset(seed);  // derives its gyro and accelerometer streams itself
  clock_.reset();
  n_gyro_events_ = 0;
  if (faults_ != nullptr)
    for (int i = 0; i < faults_->size(); ++i) {
      const model::FaultTarget target = (*faults_)[i].target;
      if (target == model::FaultTarget::kGyroBias || target == model::FaultTarget::kGyroStuck)
        gyro_events_[static_cast<std::size_t>(n_gyro_events_++)] = i;
    }
  active_.fill(false);
  line_.fill(truth.state.omega_B_radps);
  line_t_.fill(truth.t_s);
  head_ = 0;
  frame->imu = {truth.state.omega_B_radps, truth.specific_force_B_mps2};
  frame->gyro_t_s = frame->accel_t_s = truth.t_s;
  frame->has_imu = true;
}

void ImuSensor::apply_faults(double t_s, Vec3* gyro) {
  for (int j = 0; j < n_gyro_events_; ++j) {
    const auto u = static_cast<std::size_t>(j);
    const model::FaultEvent& e = (*faults_)[gyro_events_[u]];
    const double f = e.loss_at(t_s);
    if (!(f > 0.0)) {
      active_[u] = false;
      continue;
    }
    double& axis = (*gyro)[e.axis];
    if (!active_[u]) held_[u] = axis;  // a stuck axis holds what it read at the onset
    active_[u] = true;
    if (e.target == model::FaultTarget::kGyroStuck)
      axis = (1.0 - f) * axis + f * held_[u];
    else
      axis += f * e.bias_radps;
  }
}

void ImuSensor::sample(const Truth& truth, SensorFrame* frame) {
  if (!clock_.due(truth.t_s)) return;
  ImuSample s =
      imu_.sample(truth.state.omega_B_radps, truth.specific_force_B_mps2, config_.period_s);
  if (n_gyro_events_ > 0) apply_faults(truth.t_s, &s.gyro_B_radps);
  frame->imu.accel_B_mps2 = s.accel_B_mps2;
  frame->accel_t_s = truth.t_s;
  if (config_.gyro_delay_samples == 0) {
    frame->imu.gyro_B_radps = s.gyro_B_radps;
    frame->gyro_t_s = truth.t_s;
  } else {
    // line_[head_] holds the sample of delay_samples samples ago: deliver it, keep the new one.
    const auto h = static_cast<std::size_t>(head_);
    frame->imu.gyro_B_radps = line_[h];
    frame->gyro_t_s = line_t_[h];
    line_[h] = s.gyro_B_radps;
    line_t_[h] = truth.t_s;
    head_ = (head_ + 1) % config_.gyro_delay_samples;
  }
  frame->has_imu = true;
}

}  // namespace rotorftc::sensors
