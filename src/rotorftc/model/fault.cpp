#include "rotorftc/model/fault.hpp"
#include "rotorftc/math/require.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace rotorftc::model {
namespace {


}  // namespace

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
  require_not_nan(rotor >= 0 && rotor < kNumRotors, "rotor", rotor + 1, "a rotor number from 1 to 4");
  require_not_nan(std::isfinite(t_start_s) && t_start_s >= 0, "t_start_s", t_start_s,
          "a finite time >= 0 s");
  require_not_nan(t_end_s > t_start_s, "t_end_s", t_end_s, "a time after t_start_s (or infinity)");
  require_not_nan(loss >= 0 && loss <= 1, "loss", loss, "a loss of effectiveness in [0, 1]");
  require_not_nan(loss_start >= 0 && loss_start <= 1, "loss_start", loss_start,
          "a loss of effectiveness in [0, 1]");
  require_not_nan(std::isfinite(ramp_s) && ramp_s >= 0, "ramp_s", ramp_s, "a finite duration >= 0 s");
  require_not_nan(std::isfinite(period_s) && period_s > 0, "period_s", period_s,
          "a finite period > 0 s");
  require_not_nan(duty > 0 && duty <= 1, "duty", duty, "a fraction in (0, 1]");
}

void FaultSchedule::add(const FaultEvent& e) {
  e.validate();
  if (n_ >= kMaxEvents) {
    std::ostringstream os;
    os << "faults: at most " << kMaxEvents << " fault events are supported";
    throw std::invalid_argument(os.str());
  }
  events_[n_++] = e;
}

Vec4 FaultSchedule::effectiveness(double t_s) const {
  Vec4 e = Vec4::Ones();
  for (int i = 0; i < n_; ++i) e[events_[i].rotor] *= 1.0 - events_[i].loss_at(t_s);
  return e;
}

double FaultSchedule::first_onset_s() const {
  double t = std::numeric_limits<double>::infinity();
  for (int i = 0; i < n_; ++i) t = std::min(t, events_[i].t_start_s);
  return t;
}

}  // namespace rotorftc::model
