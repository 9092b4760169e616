#pragma once
// The actuator stage: plant truth -> sensors -> estimator -> controller -> actuator -> plant.
// The controller's rotor commands become what the motors are told, once per control step;
// the motors' dynamics and speed limits are the plant's (the stepper saturates). The registry
// of actuators is scenario/stages.cpp (actuator.type).
#include <array>

#include "rotorftc/math/types.hpp"
#include "rotorftc/model/fault.hpp"

namespace rotorftc::sim {

class Actuator {
 public:
  virtual ~Actuator() = default;
  virtual const char* name() const = 0;
  /// Starts a flight (the fault schedule's actuator events are read here).
  virtual void reset() = 0;
  /// The command the motors get at t_s for the controller's `cmd_rpm` (written to *out, same
  /// size). Never throws or allocates; one virtual call per control step.
  virtual void apply(double t_s, const RotorVector& cmd_rpm, RotorVector* out) = 0;
};

/// actuator.type = esc: each motor gets its command, except where an actuator fault of the
/// schedule (faults[].target actuator) acts: the command of a stuck motor blends to the one it
/// had at the onset, (1 - f) u + f u_onset (lock-in-place; f = 1 holds it there).
class EscActuator final : public Actuator {
 public:
  /// `faults` (may be null) must outlive the actuator.
  explicit EscActuator(const model::FaultSchedule* faults) : faults_(faults) {}
  const char* name() const override { return "esc"; }
  void reset() override;
  void apply(double t_s, const RotorVector& cmd_rpm, RotorVector* out) override;

 private:
  const model::FaultSchedule* faults_;
  std::array<int, model::FaultSchedule::kMaxEvents> events_{};
  std::array<bool, model::FaultSchedule::kMaxEvents> active_{};
  std::array<double, model::FaultSchedule::kMaxEvents> held_rpm_{};
  int n_events_ = 0;
};

}  // namespace rotorftc::sim
