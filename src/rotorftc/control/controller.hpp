#pragma once
// The one interface every flight controller implements. The simulator's command source calls
// update() at the controller rate with what the controller may see (ControllerObservation) and
// gets rotor speed commands back; the controller's own telemetry (column names and values) goes
// to log.csv without io, metrics or plots knowing the concrete controller.
//
// Rules for implementations (the same as for every block in rotorftc::control):
//  - update() never throws and allocates nothing; non-finite input holds the last command.
//  - telemetry_names() is fixed after construction; write_telemetry() writes exactly that many
//    values for the last update().
#include <array>
#include <cstdint>
#include <cmath>
#include <cstdio>
#include <cstddef>
#include <string>
#include <vector>

#include "rotorftc/control/trajectory.hpp"
#include "rotorftc/math/finite.hpp"
#include "rotorftc/math/types.hpp"

namespace rotorftc::control {

/// What a controller sees at one control step.
struct ControllerObservation {
  double t_s = 0.0;
  Vec3 p_W_m = Vec3::Zero();         // position, NED (m)
  Vec3 v_W_mps = Vec3::Zero();       // velocity, NED (m/s)
  Quat q_WB = Quat::Identity();      // attitude, body FRD -> world NED
  Vec3 euler_rad = Vec3::Zero();     // [phi, theta, psi] of q_WB
  Vec3 gyro_B_radps = Vec3::Zero();  // IMU: measured body rates (rad/s)
  Vec3 accel_B_mps2 = Vec3::Zero();  // IMU: measured specific force, body (m/s^2)
  RotorVector rotor_speed_rpm;       // measured rotor speeds; valid when has_rotor_speed
  bool has_rotor_speed = false;
  TrajectoryPoint ref;  // the reference at t_s
};

/// What the controller believes about rotor faults (for metrics.json; controllers without
/// fault detection report none).
struct FaultDiagnosis {
  int detected_rotor = -1;                 // 0-based; -1: no fault detected
  double detection_time_s = -1.0;          // time of the first detection; < 0: none
  RotorVector effectiveness_estimate;      // empty: the controller does not estimate it
  bool isolates = false;                   // the controller isolates faulty rotors at all
  int n_isolated = 0;                      // rotors isolated, in the order they were
  std::array<int, kMaxRotors> isolated{};  // 0-based, the first n_isolated
  std::uint32_t ever_isolated = 0;         // bit i: rotor i was isolated at some time (a
                                           // controller that clears isolations keeps it)
};

/// A discrete event (mode switch, detection), logged to events.csv with its reason.
struct ControllerEvent {
  double t_s = 0.0;
  char kind[24] = {};     // e.g. "fault_detected", "mode_switch"
  char detail[104] = {};  // human-readable reason
};

/// A controller's pending events: a ring of `Capacity` that drops the oldest when full.
/// Allocation-free; what Controller::pop_event() takes from.
template <int Capacity>
class EventQueue {
 public:
  void push(double t_s, const char* kind, const char* detail) {
    ControllerEvent& e = events_[static_cast<std::size_t>((head_ + count_) % Capacity)];
    e.t_s = t_s;
    std::snprintf(e.kind, sizeof(e.kind), "%s", kind);
    std::snprintf(e.detail, sizeof(e.detail), "%s", detail);
    if (count_ < Capacity)
      ++count_;
    else
      head_ = (head_ + 1) % Capacity;  // full: drop the oldest
  }
  bool pop(ControllerEvent* event) {
    if (count_ == 0 || event == nullptr) return false;
    *event = events_[static_cast<std::size_t>(head_)];
    head_ = (head_ + 1) % Capacity;
    --count_;
    return true;
  }
  void clear() { head_ = count_ = 0; }
  int size() const { return count_; }

 private:
  std::array<ControllerEvent, static_cast<std::size_t>(Capacity)> events_{};
  int head_ = 0, count_ = 0;
};

/// Every value a cascade-type controller reads is finite (rotor speeds only when measured); a
/// controller holds its last command otherwise.
inline bool observation_finite(const ControllerObservation& in) {
  const TrajectoryPoint& ref = in.ref;
  return math::all_finite(in.p_W_m, in.v_W_mps, in.euler_rad, in.q_WB, in.gyro_B_radps, ref.p_W_m,
                          ref.v_W_mps, ref.a_W_mps2, ref.yaw_rad, ref.yaw_rate_radps) &&
         (!in.has_rotor_speed || math::all_finite(in.rotor_speed_rpm));
}

class Controller {
 public:
  virtual ~Controller() = default;

  /// Start from the given observation: integrators zero, filters steady at the observed rates,
  /// actuator model at the observed rotor speeds.
  virtual void reset(const ControllerObservation& obs) = 0;

  /// One control step: rotor speed commands (rpm), n_rotors() entries.
  virtual RotorVector update(const ControllerObservation& obs) = 0;

  /// Control period (s); the simulator runs update() every dt_s().
  virtual double dt_s() const = 0;
  virtual int n_rotors() const = 0;

  /// Euler angles [phi, theta, psi] the controller commanded at the last update (for the
  /// attitude metrics); NaN entries where it commands no such angle (e.g. yaw given up).
  virtual Vec3 attitude_cmd_rad() const = 0;

  /// Telemetry columns appended to log.csv (names with units, fixed after construction).
  virtual std::vector<std::string> telemetry_names() const = 0;
  /// Writes telemetry_names().size() values of the last update() to out.
  virtual void write_telemetry(double* out) const = 0;

  /// Fault diagnosis so far (default: none).
  virtual FaultDiagnosis diagnosis() const { return {}; }
  /// Takes the oldest pending event, if any (default: none). Allocation-free.
  virtual bool pop_event(ControllerEvent* /*event*/) { return false; }
};

}  // namespace rotorftc::control
