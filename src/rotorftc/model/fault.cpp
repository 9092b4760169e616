#include "rotorftc/model/fault.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace rotorftc::model {

double FaultEvent::loss_at(double t) const {
  if (t < t_start_s || t >= t_end_s) return 0.0;
  switch (kind) {
    case FaultKind::kStep:
      return loss;
    case FaultKind::kRamp: {
      if (ramp_s <= 0.0) return loss;
      const double a = std::min((t - t_start_s) / ramp_s, 1.0);
      return loss_start + a * (loss - loss_start);
    }
    case FaultKind::kIntermittent: {
      const double phase = std::fmod(t - t_start_s, period_s);
      return phase < duty * period_s ? loss : 0.0;
    }
  }
  return 0.0;
}

void FaultEvent::validate() const {
  param::check_fields(*this);
  if (!(t_end_s > t_start_s))
    param::fail("t_end_s", param::format_number(t_end_s), "a time after t_start_s (or .inf)");
}

FaultSchedule::FaultSchedule(int n_rotors) : n_rotors_(n_rotors) {
  if (n_rotors < 1 || n_rotors > kMaxRotors)
    param::fail("n_rotors", std::to_string(n_rotors), "1 to " + std::to_string(kMaxRotors));
}

void FaultSchedule::add(const FaultEvent& e) {
  e.validate();
  if (e.on_rotor() && e.rotor >= n_rotors_)
    param::fail(
        "rotor", std::to_string(e.rotor + 1),
        "a rotor number from 1 to " + std::to_string(n_rotors_) + " (the vehicle's rotors)");
  if (n_ >= kMaxEvents) {
    std::ostringstream os;
    os << "faults: at most " << kMaxEvents << " fault events are supported";
    throw std::invalid_argument(os.str());
  }
  events_[n_++] = e;
}

RotorVector FaultSchedule::effectiveness(double t_s) const {
  RotorVector e = RotorVector::Ones(n_rotors_);
  for (int i = 0; i < n_; ++i)
    if (events_[i].target == FaultTarget::kRotorLoss)
      e[events_[i].rotor] *= 1.0 - events_[i].loss_at(t_s);
  return e;
}

bool FaultSchedule::update_effectiveness(double t_s, RotorVector* e) const {
  if (e->size() != n_rotors_) {
    *e = effectiveness(t_s);
    return true;
  }
  double next[kMaxRotors];
  for (int i = 0; i < n_rotors_; ++i) next[i] = 1.0;
  for (int i = 0; i < n_; ++i)
    if (events_[i].target == FaultTarget::kRotorLoss)
      next[events_[i].rotor] *= 1.0 - events_[i].loss_at(t_s);
  bool changed = false;
  for (int i = 0; i < n_rotors_; ++i) {
    changed = changed || next[i] != (*e)[i];
    (*e)[i] = next[i];
  }
  return changed;
}

double FaultSchedule::first_onset_s() const {
  double t = std::numeric_limits<double>::infinity();
  for (int i = 0; i < n_; ++i) t = std::min(t, events_[i].t_start_s);
  return t;
}

double FaultSchedule::next_change_s(double t_s) const {
  double next = std::numeric_limits<double>::infinity();
  auto consider = [&](double b) {
    if (b > t_s) next = std::min(next, b);
  };
  for (int i = 0; i < n_; ++i) {
    const FaultEvent& e = events_[i];
    if (e.target != FaultTarget::kRotorLoss) continue;  // the effectiveness does not change
    consider(e.t_start_s);
    consider(e.t_end_s);
    const bool active = t_s >= e.t_start_s && t_s < e.t_end_s;
    if (e.kind == FaultKind::kRamp && e.ramp_s > 0.0) {
      const double ramp_end = e.t_start_s + e.ramp_s;
      if (active && t_s < ramp_end) return t_s;
      consider(ramp_end);
    }
    if (e.kind == FaultKind::kIntermittent && active) return t_s;
  }
  return next;
}

}  // namespace rotorftc::model
