#pragma once
// Faults as data. A fault event has a level f(t) in [0, 1] (step, ramp or intermittent) and a
// target, the stage of the flight it acts on: a rotor's effectiveness (Eq. 11-12: thrust and
// torque scaled alike, T_i = (1 - f_i) b Omega_i^2, Q_i = (1 - f_i) d Omega_i^2; the plant), an
// actuator stuck in place (the motor's command blends to the one it had at the onset: the
// actuator stage, sim/actuator.hpp) or a gyro axis biased or stuck (the sensor stage,
// sensors/imu_sensor.hpp).
#include <array>
#include <limits>

#include "rotorftc/math/types.hpp"
#include "rotorftc/param/schema.hpp"

namespace rotorftc::model {

enum class FaultKind {
  kStep,          // f = loss from t_start_s on (the paper's Eq. 12)
  kRamp,          // f goes linearly from loss_start to loss over ramp_s, then holds
  kIntermittent,  // f = loss during the first duty fraction of each period, 0 otherwise
};

enum class FaultTarget {
  kRotorLoss,      // effectiveness 1 - f of the rotor (the plant)
  kActuatorStuck,  // the rotor's command: (1 - f) u + f u_onset, lock-in-place (the actuator)
  kGyroBias,       // the gyro axis reads f * bias_radps more (the sensor)
  kGyroStuck,      // the gyro axis reads (1 - f) omega + f omega_onset (the sensor)
};

struct FaultEvent {
  int rotor = 0;  // rotor index 0..n-1 (rotor 1 of the paper is index 0)
  FaultTarget target = FaultTarget::kRotorLoss;
  int axis = 0;           // gyro faults: body axis 0..2 (x, y, z)
  double bias_radps = 0;  // kGyroBias: the bias at f = 1 (rad/s)
  FaultKind kind = FaultKind::kStep;
  double t_start_s = 0.0;                                    // onset time t_f
  double t_end_s = std::numeric_limits<double>::infinity();  // fault clears at this time
  double loss = 0.0;                                         // f in [0, 1]; 1 is a lost rotor
  double loss_start = 0.0;                                   // kRamp: level at t_start_s
  double ramp_s = 0.0;    // kRamp: duration of the ramp (s), >= 0
  double period_s = 1.0;  // kIntermittent: period (s), > 0
  double duty = 0.5;      // kIntermittent: fraction of the period the fault is on, (0, 1]

  /// Loss of this event alone at time t (0 when inactive).
  double loss_at(double t_s) const;
  /// The fault acts on a rotor (its effectiveness or its motor's command), not on a sensor.
  bool on_rotor() const {
    return target == FaultTarget::kRotorLoss || target == FaultTarget::kActuatorStuck;
  }
  /// Field ranges plus t_end_s > t_start_s; the rotor against the vehicle is checked by
  /// FaultSchedule. Throws std::invalid_argument naming the field, value and expected range.
  void validate() const;

  template <class V>
  static void fields(V& v) {
    using param::Range;
    v.index1(
        "rotor", &FaultEvent::rotor, Range::closed(1, kMaxRotors),
        "rotor number, 1 to the vehicle's rotor count (s500: 1 right, 2 left, 3 front, 4 rear)");
    v.enumeration("target", &FaultEvent::target,
                  {{"rotor", FaultTarget::kRotorLoss},
                   {"actuator", FaultTarget::kActuatorStuck},
                   {"gyro_bias", FaultTarget::kGyroBias},
                   {"gyro_stuck", FaultTarget::kGyroStuck}},
                  "what fails: rotor (its effectiveness 1 - f), actuator (rotor's motor stuck: "
                  "its command blends to the one at the onset by f), gyro_bias (axis reads f * "
                  "bias_radps more), gyro_stuck (axis blends to its reading at the onset by f)");
    v.index1("axis", &FaultEvent::axis, Range::closed(1, 3),
             "gyro_bias, gyro_stuck: the body axis (1 x forward, 2 y right, 3 z down)");
    v.number("bias_radps", &FaultEvent::bias_radps, "rad/s", Range::closed(-100, 100),
             "gyro_bias: the bias at level f = 1 (the level is loss, ramped or intermittent)");
    v.enumeration("type", &FaultEvent::kind,
                  {{"step", FaultKind::kStep},
                   {"ramp", FaultKind::kRamp},
                   {"intermittent", FaultKind::kIntermittent}},
                  "step (Eq. 12), linear ramp, or intermittent on/off");
    v.number("loss", &FaultEvent::loss, "", Range::closed(0, 1),
             "fault level f: for a rotor its loss of effectiveness (thrust and torque), 1 = rotor "
             "lost; for the other targets how far the fault has gone (1: fully)");
    v.number("t_start_s", &FaultEvent::t_start_s, "s", Range::closed(0, 1e6), "onset time t_f");
    v.number("t_end_s", &FaultEvent::t_end_s, "s", Range::open_closed(0, param::kInf),
             "the fault clears at this time (.inf: never)");
    v.number("loss_start", &FaultEvent::loss_start, "", Range::closed(0, 1),
             "ramp: loss at t_start_s");
    v.number("ramp_s", &FaultEvent::ramp_s, "s", Range::closed(0, 1e6),
             "ramp: duration from loss_start to loss");
    v.number("period_s", &FaultEvent::period_s, "s", Range::open_closed(0, 1e6),
             "intermittent: period");
    v.number("duty", &FaultEvent::duty, "", Range::open_closed(0, 1),
             "intermittent: fraction of each period the fault is on");
  }
};

/// Up to kMaxEvents fault events (several rotors, or several events on one rotor). Events on the
/// same rotor combine multiplicatively on the effectiveness: e = prod(1 - f_event). Only rotor
/// events act on the effectiveness; the other targets are read by their stages.
class FaultSchedule {
 public:
  static constexpr int kMaxEvents = 16;

  /// A schedule for a vehicle with n_rotors rotors (1..kMaxRotors).
  explicit FaultSchedule(int n_rotors);

  /// Throws std::invalid_argument when full, when the event is invalid or its rotor is not
  /// one of this vehicle's.
  void add(const FaultEvent& e);
  int size() const { return n_; }
  const FaultEvent& operator[](int i) const { return events_[i]; }
  void clear() { n_ = 0; }

  /// Per-rotor effectiveness 1 - f_i at time t (Eq. 12 generalised), n_rotors entries.
  RotorVector effectiveness(double t_s) const;
  /// Writes the effectiveness at time t into *e (sized n_rotors; no copy, no allocation) and
  /// says whether it changed.
  bool update_effectiveness(double t_s, RotorVector* e) const;
  /// Per-rotor loss f_i at time t.
  RotorVector loss(double t_s) const { return RotorVector::Ones(n_rotors_) - effectiveness(t_s); }
  int n_rotors() const { return n_rotors_; }
  /// Earliest onset among the events of any target (infinity when there is none).
  double first_onset_s() const;
  /// The earliest time after t_s at which the effectiveness can differ from its value at t_s:
  /// the next onset, end or end of a ramp, or t_s itself while a ramp or an intermittent fault
  /// is active (it may change at every step). Infinity when it never changes again. The
  /// simulator evaluates the schedule only from then on.
  double next_change_s(double t_s) const;

 private:
  std::array<FaultEvent, kMaxEvents> events_{};
  int n_ = 0;
  int n_rotors_;
};

}  // namespace rotorftc::model
