#pragma once
// The flight builder: the one place a Scenario becomes a flight. FlightBuilder holds what every
// flight of a scenario shares (the true plant, the simulator's configuration, the trajectory,
// the initial state, the controller's model); Flight is one flight of it with its own parts
// (faults, wind, the sensor chain, the estimator, the controller, the actuator) around the one
// step loop, sim::Stepper:
//
//   plant truth -> sensors -> estimator -> controller -> actuator -> plant
//
// The controller sees only what the estimator and the sensors give it. run_scenario (the CLI,
// campaigns, `rotorftc paper`, the bench), the Python module's run, Simulation and
// BatchSimulation (and so its environments) all fly a Flight.
#include <cstdint>
#include <memory>
#include <vector>

#include "rotorftc/environment/wind.hpp"
#include "rotorftc/estimation/estimator.hpp"
#include "rotorftc/model/fault.hpp"
#include "rotorftc/scenario/metrics.hpp"
#include "rotorftc/scenario/runner.hpp"
#include "rotorftc/scenario/scenario.hpp"
#include "rotorftc/sensors/sensor.hpp"
#include "rotorftc/sim/actuator.hpp"
#include "rotorftc/sim/stepper.hpp"

namespace rotorftc::scenario {

/// The simulator's configuration of a scenario (sim.*, duration_s, controller.rate_hz).
sim::SimConfig sim_config(const Scenario& s);

/// What every flight of one scenario shares, read-only while flying.
class FlightBuilder {
 public:
  /// Builds the true plant (true_vehicle), the configuration and the initial state
  /// (initial.offset_m, initial.euler_rad, initial.rate_radps on the trajectory's start).
  explicit FlightBuilder(const Scenario& s);

  const Scenario& scenario() const { return s_; }
  const model::MultirotorPlant& plant() const { return plant_; }
  const sim::SimConfig& sim_config() const { return cfg_; }
  double control_period_s() const { return cfg_.dt_s * cfg_.control_decimation; }
  const control::Trajectory& trajectory() const { return *trajectory_; }
  const model::PlantState& initial_state() const { return initial_; }
  /// The controller's model of the vehicle: the vehicle with model_error.* applied.
  const model::VehicleParams& controller_model() const { return model_; }
  /// The controller controller.type names, built from controller_model().
  std::unique_ptr<control::Controller> make_controller() const;
  /// The metrics' settings (metrics.*; the fault onset is the scenario's first fault's).
  MetricsConfig metrics_config() const;

 private:
  Scenario s_;
  model::MultirotorPlant plant_;
  sim::SimConfig cfg_;
  std::unique_ptr<control::Trajectory> trajectory_;
  model::PlantState initial_;
  model::VehicleParams model_;
};

/// Who commands the rotors: a controller (the scenario's, or one given), or the caller (step()).
enum class Pilot { kController, kCaller };

class Flight {
 public:
  static constexpr std::size_t kMaxEvents = 256;  // kept per flight (events past it are dropped)

  /// `builder` must outlive the flight. Pilot::kController flies `controller` when given (it
  /// must outlive the flight), else the scenario's controller.type.
  Flight(const FlightBuilder& builder, Pilot pilot, control::Controller* controller = nullptr);
  Flight(const Flight&) = delete;
  Flight& operator=(const Flight&) = delete;

  /// Starts the flight at the initial state: turbulence and sensor noise from `seed` (the
  /// streams run_scenario derives from the scenario's seed), the scenario's faults or `fault`
  /// instead (std::invalid_argument if it does not fit the vehicle), the controller reset, and
  /// the sensors and estimator of the first control step. `observer` (may be null) sees every
  /// physics step.
  void reset(std::uint64_t seed, const model::FaultEvent* fault = nullptr,
             sim::Observer* observer = nullptr);
  /// Pilot::kController: the controller flies one control period.
  sim::Status fly();
  /// The caller's rotor commands (rpm) through the actuator for one control period.
  sim::Status step(const RotorVector& cmd_rpm);
  /// The whole flight from reset(scenario seed) with the controller: metrics, optional log.
  RunOutput run(const RunOptions& options);

  bool done() const { return stepper_.done(); }
  const sim::Stepper& stepper() const { return stepper_; }
  const FlightBuilder& builder() const { return b_; }
  /// The current control step's sensor readings and estimate, and what the controller sees.
  const sensors::SensorFrame& sensors() const { return frame_; }
  const estimation::StateEstimate& estimate() const { return estimate_; }
  /// The estimator stage itself (e.g. a filter's covariance).
  const estimation::Estimator& estimator() const { return *estimator_; }
  const control::ControllerObservation& observation() const { return obs_; }
  /// What a controller is reset with at reset() (the initial estimate, the initial rotor
  /// speeds), for a controller flown beside the flight (the Python environments' expert).
  const control::ControllerObservation& reset_observation() const { return obs0_; }
  const std::vector<control::ControllerEvent>& events() const { return events_; }

  /// A stretch of memory a control step of this flight reads or writes.
  struct MemoryRange {
    const void* begin = nullptr;
    std::size_t bytes = 0;
  };
  static constexpr int kHotRanges = 8;
  /// Where a control step of this flight reads and writes, in at most kHotRanges stretches
  /// (returns how many): the flight's own step state (not its fault table, read only where the
  /// faults change, nor the controller's reset observation) and the start of each stage
  /// object. A batch of thousands of flights, whose state does not stay in the caches, asks the
  /// caches for the next flight's while it steps one (the Python module's BatchSimulation).
  /// Valid until the flight is destroyed.
  int hot_memory(MemoryRange* out) const;

 private:
  void sense();  // sensors, estimator and observation of the control step the stepper is at
  void reset_controller();

  const FlightBuilder& b_;
  model::FaultSchedule faults_;
  environment::WindModel wind_;
  std::vector<std::unique_ptr<sensors::Sensor>> sensors_;  // after faults_: they read it
  std::unique_ptr<estimation::Estimator> estimator_;
  std::unique_ptr<sim::Actuator> actuator_;
  std::unique_ptr<control::Controller> own_;
  control::Controller* controller_ = nullptr;  // null: Pilot::kCaller
  sim::Stepper stepper_;
  sensors::SensorFrame frame_;
  estimation::StateEstimate estimate_;
  control::ControllerObservation obs_;
  control::ControllerObservation obs0_;  // reset_observation()
  RotorVector cmd_;
  std::vector<control::ControllerEvent> events_;
};

}  // namespace rotorftc::scenario
