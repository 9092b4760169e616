#include "rotorftc/sensors/imu_sensor.hpp"

#include <stdexcept>
#include <string>

namespace rotorftc::sensors {
namespace {

std::string num(double v) { return param::format_number(v); }

}  // namespace

ImuSensor::ImuSensor(const ImuSensorConfig& config, const model::FaultSchedule* faults)
    : config_(config),
      sample_period_s_(config.noise.rate_hz > 0.0 ? 1.0 / config.noise.rate_hz : config.period_s),
      imu_(config.noise, 0),
      clock_(config.noise.rate_hz > 0.0 ? sample_period_s_ : config.period_s),
      faults_(faults) {
  if (config_.gyro_delay_samples < 0 ||
      config_.gyro_delay_samples > ImuSensorConfig::kMaxDelaySamples)
    throw std::invalid_argument("gyro_delay_steps = " + std::to_string(config_.gyro_delay_samples) +
                                ": expected 0 to " +
                                std::to_string(ImuSensorConfig::kMaxDelaySamples));
  if (!(config_.period_s > 0.0))
    throw std::invalid_argument("imu period_s = " + std::to_string(config_.period_s) +
                                ": expected a positive sampling period (s)");
  if (sample_period_s_ < config_.period_s * (1.0 - 1e-9))
    throw std::invalid_argument(
        "imu.rate_hz = " + num(config_.noise.rate_hz) + ": expected at most the control rate, " +
        num(1.0 / config_.period_s) + " Hz (the IMU is read at control steps), or 0");
  if (delay_slots(config_.noise.delay_s, sample_period_s_) > ImuSensorConfig::kLineSlots)
    throw std::invalid_argument("imu.delay_s = " + num(config_.noise.delay_s) +
                                ": too long for the delay line at this rate (at most " +
                                std::to_string(ImuSensorConfig::kLineSlots - 2) + " samples)");
  has_lever_ = config_.noise.position_m != Vec3::Zero();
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
  last_omega_ = truth.state.omega_B_radps;
  last_t_s_ = truth.t_s;
  const Vec3 lever = has_lever_ ? lever_arm(truth) : Vec3::Zero();
  frame->imu = {truth.state.omega_B_radps, truth.specific_force_B_mps2 + lever, false};
  frame->gyro_t_s = frame->accel_t_s = truth.t_s;
  frame->has_imu = true;
  frame->imu_count = frame->imu_clipped_count = 0;
  imu_line_.clear();
  imu_line_.reset_sequence();
  delivered_seq_ = 0;
  // Before the flight the IMU at rest read the truth at t = 0: the delay line starts full.
  if (config_.noise.delay_s > 0.0) imu_line_.push(truth.t_s - config_.noise.delay_s, frame->imu);
}

Vec3 ImuSensor::lever_arm(const Truth& truth) {
  const Vec3& w = truth.state.omega_B_radps;
  const double dt = truth.t_s - last_t_s_;
  const Vec3 w_dot = dt > 0.0 ? Vec3((w - last_omega_) / dt) : Vec3::Zero();
  last_omega_ = w;
  last_t_s_ = truth.t_s;
  const Vec3& r = config_.noise.position_m;
  return w.cross(w.cross(r)) + w_dot.cross(r);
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

void ImuSensor::deliver(const ImuSample& s, double t_s, SensorFrame* frame) {
  frame->imu.accel_B_mps2 = s.accel_B_mps2;
  frame->imu.clipped = s.clipped;
  frame->accel_t_s = t_s;
  ++frame->imu_count;
  if (s.clipped) ++frame->imu_clipped_count;
  if (config_.gyro_delay_samples == 0) {
    frame->imu.gyro_B_radps = s.gyro_B_radps;
    frame->gyro_t_s = t_s;
  } else {
    // line_[head_] holds the sample of delay_samples samples ago: deliver it, keep the new one.
    const auto h = static_cast<std::size_t>(head_);
    frame->imu.gyro_B_radps = line_[h];
    frame->gyro_t_s = line_t_[h];
    line_[h] = s.gyro_B_radps;
    line_t_[h] = t_s;
    head_ = (head_ + 1) % config_.gyro_delay_samples;
  }
  frame->has_imu = true;
}

void ImuSensor::sample(const Truth& truth, SensorFrame* frame) {
  const Vec3 lever = has_lever_ ? lever_arm(truth) : Vec3::Zero();
  if (clock_.due(truth.t_s)) {
    ImuSample s = has_lever_ ? imu_.sample(truth.state.omega_B_radps,
                                           truth.specific_force_B_mps2 + lever, sample_period_s_)
                             : imu_.sample(truth.state.omega_B_radps, truth.specific_force_B_mps2,
                                           sample_period_s_);
    if (n_gyro_events_ > 0) apply_faults(truth.t_s, &s.gyro_B_radps);
    if (!(config_.noise.delay_s > 0.0)) {
      deliver(s, truth.t_s, frame);
      return;
    }
    imu_line_.push(truth.t_s, s);
  }
  if (!(config_.noise.delay_s > 0.0)) return;
  const auto* e = imu_line_.ready(truth.t_s, config_.noise.delay_s);
  if (e == nullptr || e->seq == delivered_seq_) return;
  delivered_seq_ = e->seq;
  deliver(e->value, e->t_s, frame);
}

}  // namespace rotorftc::sensors
