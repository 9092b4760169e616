#pragma once
// The one step loop of rotorftc. The caller gives one rotor command per control step and reads
// the state back: scenario::Flight (every closed-loop flight: the CLI, campaigns, the Python
// module, the bench), sim::Simulation (open-loop command sources such as a replayed table),
// and a user's own outer loop. Per physics step: observers, the plant's input prepared where it
// changed, integration, the flight rules, then the world (faults, wind) of the next step.
#include <cstdint>
#include <string>

#include "rotorftc/sim/simulation.hpp"

namespace rotorftc::sim {

class Stepper {
 public:
  /// wind may be null (calm air); the references must outlive the stepper. Validates the
  /// configuration.
  Stepper(const model::MultirotorPlant& plant, const SimConfig& config,
          const model::FaultSchedule& faults, environment::WindModel* wind);

  /// Starts a flight at `initial` (time 0) and prepares the first control step: the faults and
  /// the wind of step 0. The wind model is not reseeded here (reset it before, for a new
  /// turbulence sequence). `observer` (may be null) sees every physics step of this flight,
  /// once more at the final time when it runs to the end, and its end.
  void reset(const model::PlantState& initial, Observer* observer = nullptr);

  /// Holds `cmd_rpm` (saturated to the rotor limits: the one place a command is saturated) for
  /// one control period, i.e. control_decimation physics steps, fewer when the flight ends or
  /// stops; then prepares the next control step. Returns the status (kRunning while the flight
  /// goes on). After the flight has ended, does nothing. Allocates nothing.
  Status step(const RotorVector& cmd_rpm);

  bool done() const { return status_ != Status::kRunning; }
  Status status() const { return status_; }
  const std::string& message() const { return message_; }  // why it stopped (not completed)
  double t_s() const { return static_cast<double>(k_) * config_.dt_s; }
  std::int64_t physics_steps() const { return k_; }
  const model::PlantState& state() const { return state_; }
  const model::PlantInput& input() const { return input_; }  // last command, effectiveness, wind
  /// What an accelerometer senses now (body frame, m/s^2), with this step's wind and faults.
  Vec3 specific_force_B() const { return plant_.specific_force_B(state_, input_); }
  const SimConfig& config() const { return config_; }
  const model::MultirotorPlant& plant() const { return plant_; }
  /// The flight so far (status, end time, steps, message, state).
  RunResult result() const;

 private:
  template <int N>
  void advance();  // one control period at a rotor block of N (4, 6 or 8, >= the rotor count)
  void finish();   // the end of the flight: the end rule, the observer's last step and end

  const model::MultirotorPlant& plant_;
  SimConfig config_;
  World world_;  // after config_: both hold a reference to it
  FlightRules rules_;
  Observer* observer_ = nullptr;

  std::int64_t n_ = 0;
  std::int64_t k_ = 0;
  model::PlantState state_;
  model::StateVector x_;  // the first kRotor + N entries are integrated
  model::PlantInput input_;
  model::MultirotorPlant::StepInput step_input_;
  bool effectiveness_changed_ = false;
  Status status_ = Status::kRunning;
  std::string message_;
};

}  // namespace rotorftc::sim
