#include "rotorftc/sensors/rotor_speed.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace rotorftc::sensors {

RotorSpeedSensor::RotorSpeedSensor(const RotorSpeedParams& params, double control_period_s)
    : p_(params),
      // At or above the control rate: every control step (a period of 0 is due at every call).
      clock_(1.0 / params.rate_hz <= control_period_s * (1.0 + 1e-9) ? 0.0 : 1.0 / params.rate_hz) {
  const double period = std::max(clock_.period_s(), control_period_s);
  if (delay_slots(p_.delay_s, period) > kLineSlots)
    throw std::invalid_argument("rotor_speed.delay_s = " + param::format_number(p_.delay_s) +
                                ": too long for the delay line at this rate");
}

void RotorSpeedSensor::reset(std::uint64_t seed, const Truth& truth, SensorFrame* frame) {
  rng_.reseed(math::derive_seed(seed, static_cast<std::uint64_t>(math::Stream::kRotorSpeed)));
  clock_.reset();
  line_.clear();
  line_.reset_sequence();
  delivered_seq_ = 0;
  frame->rotor_speed_rpm = truth.state.rotor_speed_rpm;
  frame->rotor_speed_t_s = truth.t_s;
  frame->has_rotor_speed = true;
  if (p_.delay_s > 0.0) line_.push(truth.t_s - p_.delay_s, truth.state.rotor_speed_rpm);
}

void RotorSpeedSensor::sample(const Truth& truth, SensorFrame* frame) {
  if (clock_.due(truth.t_s)) {
    RotorVector w = truth.state.rotor_speed_rpm;
    if (p_.noise_rpm > 0.0)
      for (Eigen::Index i = 0; i < w.size(); ++i) w[i] += p_.noise_rpm * rng_.normal();
    if (!(p_.delay_s > 0.0)) {
      frame->rotor_speed_rpm = w;
      frame->rotor_speed_t_s = truth.t_s;
      return;
    }
    line_.push(truth.t_s, w);
  }
  if (!(p_.delay_s > 0.0)) return;
  const auto* e = line_.ready(truth.t_s, p_.delay_s);
  if (e == nullptr || e->seq == delivered_seq_) return;
  delivered_seq_ = e->seq;
  frame->rotor_speed_rpm = e->value;
  frame->rotor_speed_t_s = e->t_s;
}

}  // namespace rotorftc::sensors
