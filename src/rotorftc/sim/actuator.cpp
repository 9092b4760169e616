#include "rotorftc/sim/actuator.hpp"

namespace rotorftc::sim {

void EscActuator::reset() {
  n_events_ = 0;
  if (faults_ != nullptr)
    for (int i = 0; i < faults_->size(); ++i)
      if ((*faults_)[i].target == model::FaultTarget::kActuatorStuck)
        events_[static_cast<std::size_t>(n_events_++)] = i;
  active_.fill(false);
}

void EscActuator::apply(double t_s, const RotorVector& cmd_rpm, RotorVector* out) {
  *out = cmd_rpm;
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
