#pragma once
// Rotor faults as data (Eq. 11-12): a loss of effectiveness f in [0, 1] scales a rotor's thrust and
// torque alike, T_i = (1 - f_i) b Omega_i^2, Q_i = (1 - f_i) d Omega_i^2.
#include <array>
#include <limits>

#include "rotorftc/model/vehicle_params.hpp"

namespace rotorftc::model {

enum class FaultKind {
  kStep,          // f = loss from t_start_s on (the paper's Eq. 12)
  kRamp,          // f goes linearly from loss_start to loss over ramp_s, then holds
  kIntermittent,  // f = loss during the first duty fraction of each period, 0 otherwise
};

struct FaultEvent {
  int rotor = 0;                  // rotor index 0..3 (rotor 1 of the paper is index 0)
  FaultKind kind = FaultKind::kStep;
  double t_start_s = 0.0;         // onset time t_f
  double t_end_s = std::numeric_limits<double>::infinity();  // fault clears at this time
  double loss = 0.0;              // f in [0, 1]; 1 is a lost rotor
  double loss_start = 0.0;        // kRamp: level at t_start_s
  double ramp_s = 0.0;            // kRamp: duration of the ramp (s), >= 0
  double period_s = 1.0;          // kIntermittent: period (s), > 0
  double duty = 0.5;              // kIntermittent: fraction of the period the fault is on, (0, 1]

  /// Loss of this event alone at time t (0 when inactive).
  double loss_at(double t_s) const;
  /// Throws std::invalid_argument naming the field, value and expected range.
  void validate() const;
};

/// Up to kMaxEvents fault events (several rotors, or several events on one rotor). Events on the
/// same rotor combine multiplicatively on the effectiveness: e = prod(1 - f_event).
class FaultSchedule {
 public:
  static constexpr int kMaxEvents = 16;

  /// Throws std::invalid_argument when full or when the event is invalid.
  void add(const FaultEvent& e);
  int size() const { return n_; }
  const FaultEvent& operator[](int i) const { return events_[i]; }
  void clear() { n_ = 0; }

  /// Per-rotor effectiveness 1 - f_i at time t (Eq. 12 generalised).
  Vec4 effectiveness(double t_s) const;
  /// Per-rotor loss f_i at time t.
  Vec4 loss(double t_s) const { return Vec4::Ones() - effectiveness(t_s); }
  /// Earliest onset among the events (infinity when there is none).
  double first_onset_s() const;

 private:
  std::array<FaultEvent, kMaxEvents> events_{};
  int n_ = 0;
};

}  // namespace rotorftc::model
