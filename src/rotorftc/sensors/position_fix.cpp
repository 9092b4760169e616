#include "rotorftc/sensors/position_fix.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace rotorftc::sensors {

PositionFixSensor::PositionFixSensor(const PositionFixParams& params, double control_period_s)
    : p_(params.resolved()), clock_(1.0 / p_.rate_hz) {
  if (delay_slots(p_.delay_s, std::max(1.0 / p_.rate_hz, control_period_s)) > kLineSlots)
    throw std::invalid_argument("position.delay_s = " + param::format_number(p_.delay_s) +
                                ": too long for the delay line at this rate");
}

void PositionFixSensor::reset(std::uint64_t seed, const Truth&, SensorFrame* frame) {
  rng_.reseed(math::derive_seed(seed, static_cast<std::uint64_t>(math::Stream::kPositionFix)));
  clock_.reset();
  line_.clear();
  line_.reset_sequence();
  delivered_seq_ = 0;
  frame->has_fix = false;  // no fix before the first is delivered
  frame->fix_count = 0;
}

void PositionFixSensor::sample(const Truth& truth, SensorFrame* frame) {
  const double t = truth.t_s;
  const bool out = p_.outage_duration_s > 0.0 && t >= p_.outage_start_s &&
                   t < p_.outage_start_s + p_.outage_duration_s;
  if (clock_.due(t) && !out) {
    Fix f{truth.state.p_W_m, truth.state.v_W_mps};
    for (int i = 0; i < 3; ++i)
      f.p_W_m[i] += (i < 2 ? p_.noise_m : p_.noise_vertical_m) * rng_.normal();
    if (p_.velocity_noise_mps > 0.0)
      for (int i = 0; i < 3; ++i) f.v_W_mps[i] += p_.velocity_noise_mps * rng_.normal();
    line_.push(t, f);
  }
  const auto* e = line_.ready(t, p_.delay_s);
  if (e == nullptr || e->seq == delivered_seq_) return;
  delivered_seq_ = e->seq;
  frame->fix_p_W_m = e->value.p_W_m;
  frame->fix_v_W_mps = e->value.v_W_mps;
  frame->fix_t_s = e->t_s;
  frame->has_fix = true;
  frame->has_fix_velocity = p_.velocity_noise_mps > 0.0;
  ++frame->fix_count;
}

}  // namespace rotorftc::sensors
