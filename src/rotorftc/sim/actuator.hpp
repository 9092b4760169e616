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
  /// After reset(): the motors ran at `rpm` before the flight (what a delayed actuator delivers
  /// until the first command arrives).
  virtual void prime(const RotorVector& rpm) { (void)rpm; }
  /// The command the motors get at t_s for the controller's `cmd_rpm` (written to *out, same
  /// size). Never throws or allocates; one virtual call per control step.
  virtual void apply(double t_s, const RotorVector& cmd_rpm, RotorVector* out) = 0;
};

/// actuator.type = esc: each motor gets its command delay_steps control steps late
/// (actuator.delay_s), except where an actuator fault of the schedule (faults[].target
/// actuator) acts: the command of a stuck motor blends to the one it had at the onset,
/// (1 - f) u + f u_onset (lock-in-place; f = 1 holds it there).
class EscActuator final : public Actuator {
 public:
  static constexpr int kMaxDelaySteps = 250;
  /// `faults` (may be null) must outlive the actuator. delay_steps from 0 to kMaxDelaySteps
  /// (std::invalid_argument otherwise).
  explicit EscActuator(const model::FaultSchedule* faults, int delay_steps = 0);
  const char* name() const override { return "esc"; }
  void reset() override;
  void prime(const RotorVector& rpm) override;
  void apply(double t_s, const RotorVector& cmd_rpm, RotorVector* out) override;
  /// The whole control steps of a latency delay_s at control period period_s: the command
  /// reaches the motors at the first control step at or after the delay.
  static int delay_steps(double delay_s, double period_s);

 private:
  // What apply() reads at every control step first, the 20 kB delay line last: a batch of
  // thousands of flights touches one page of the actuator per step, not two.
  int delay_ = 0;
  int head_ = 0;
  const model::FaultSchedule* faults_;
  int n_events_ = 0;
  std::array<int, model::FaultSchedule::kMaxEvents> events_{};
  std::array<bool, model::FaultSchedule::kMaxEvents> active_{};
  std::array<double, model::FaultSchedule::kMaxEvents> held_rpm_{};
  std::array<RotorVector, kMaxDelaySteps> line_{};  // line_[head_]: the command delay_ steps ago
};

}  // namespace rotorftc::sim
