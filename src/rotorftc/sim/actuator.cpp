#include "rotorftc/sim/actuator.hpp"

#include <stdexcept>
#include <string>

#include "rotorftc/math/steps.hpp"

namespace rotorftc::sim {

EscActuator::EscActuator(const model::FaultSchedule* faults, int delay_steps)
    : delay_(delay_steps), faults_(faults) {
  if (delay_steps < 0 || delay_steps > kMaxDelaySteps)
    throw std::invalid_argument("actuator delay of " + std::to_string(delay_steps) +
                                " control steps: expected 0 to " + std::to_string(kMaxDelaySteps));
}

int EscActuator::delay_steps(double delay_s, double period_s) {
  return math::steps_at_or_after(delay_s, period_s);
}

void EscActuator::prime(const RotorVector& rpm) {
  for (int i = 0; i < delay_; ++i) line_[static_cast<std::size_t>(i)] = rpm;
  head_ = 0;
}

void EscActuator::reset() {
  for (int i = 0; i < delay_; ++i) line_[static_cast<std::size_t>(i)].resize(0);
  head_ = 0;
  n_events_ = 0;
  if (faults_ != nullptr)
    for (int i = 0; i < faults_->size(); ++i)
      if ((*faults_)[i].target == model::FaultTarget::kActuatorStuck)
        events_[static_cast<std::size_t>(n_events_++)] = i;
  active_.fill(false);
}

void EscActuator::apply(double t_s, const RotorVector& cmd_rpm, RotorVector* out) {
  if (delay_ == 0) {
    *out = cmd_rpm;
  } else {
    auto& slot = line_[static_cast<std::size_t>(head_)];
    *out = slot.size() == cmd_rpm.size() ? slot : cmd_rpm;  // unprimed: no earlier command
    slot = cmd_rpm;
    head_ = (head_ + 1) % delay_;
  }
  for (int j = 0; j < n_events_; ++j) {
    const auto u = static_cast<std::size_t>(j);
    const model::FaultEvent& e = (*faults_)[events_[u]];
    const double f = e.loss_at(t_s);
    if (!(f > 0.0) || e.rotor >= out->size()) {
      active_[u] = false;
      continue;
    }
    double& c = (*out)[e.rotor];
    if (!active_[u]) held_rpm_[u] = c;  // the command at the onset
    active_[u] = true;
    c = (1.0 - f) * c + f * held_rpm_[u];
  }
}

}  // namespace rotorftc::sim
