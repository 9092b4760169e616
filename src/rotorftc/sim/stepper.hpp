#pragma once
// Simulation::run turned inside out: the caller gives one rotor command per control step and
// reads the state back (the Python module's Simulation and BatchSimulation, a user's own outer
// loop, learning environments). The order of operations per physics step is run()'s, so the
// same commands give bit-identical states (tests/sim/stepper_test.cpp).
#include <cstdint>
#include <string>

#include "rotorftc/sim/simulation.hpp"

namespace rotorftc::sim {

class Stepper {
 public:
  /// As Simulation: wind and imu may be null; the references must outlive the stepper.
  Stepper(const model::MultirotorPlant& plant, const SimConfig& config,
          const model::FaultSchedule& faults, environment::WindModel* wind, sensors::Imu* imu);

  /// Starts a flight at `initial` (time 0) and prepares the first control step: faults, wind
  /// and the IMU sample of step 0, i.e. what a command source sees at t = 0. The wind and IMU
  /// models are not reseeded here (reset them before, for a new noise sequence).
  void reset(const model::PlantState& initial);

  /// Holds `cmd_rpm` (saturated to the rotor limits) for one control period, i.e.
  /// control_decimation physics steps, fewer when the flight ends or stops; then prepares the
  /// next control step. Returns the status (kRunning while the flight goes on). After the
  /// flight has ended, does nothing.
  Status step(const RotorVector& cmd_rpm);

  bool done() const { return status_ != Status::kRunning; }
  Status status() const { return status_; }
  const std::string& message() const { return message_; }  // why it stopped (not completed)
  double t_s() const { return static_cast<double>(k_) * config_.dt_s; }
  std::int64_t physics_steps() const { return k_; }
  const model::PlantState& state() const { return state_; }
  const sensors::ImuSample& imu() const { return imu_sample_; }
  const model::PlantInput& input() const { return input_; }  // last command, effectiveness, wind
  const SimConfig& config() const { return config_; }
  const model::MultirotorPlant& plant() const { return plant_; }

 private:
  /// The start of physics step k_ before the command (StepEnvironment, as in run()).
  void begin_step();

  const model::MultirotorPlant& plant_;
  SimConfig config_;
  StepEnvironment world_;  // after config_: both hold a reference to it
  FlightRules rules_;

  std::int64_t n_ = 0;
  std::int64_t k_ = 0;
  model::PlantState state_;
  model::StateVector x_;
  model::PlantInput input_;
  model::MultirotorPlant::StepInput step_input_;
  sensors::ImuSample imu_sample_;
  bool effectiveness_changed_ = false;
  Status status_ = Status::kRunning;
  std::string message_;
};

}  // namespace rotorftc::sim
