#pragma once
// Runs one scenario: the flight builder (flight.hpp) builds the plant (the vehicle), the
// controller named by controller.type (on the vehicle with the
// model_error.* scales, model_error.hpp), the trajectory, faults, wind, sensors, estimator and
// actuator; the flight flies it on the one step loop and returns the metrics. Optional CSV log
// and events.
#include <memory>
#include <string>
#include <vector>

#include "rotorftc/scenario/metrics.hpp"
#include "rotorftc/scenario/scenario.hpp"

namespace rotorftc::scenario {

struct RunOptions {
  std::string log_path;  // empty: no log (also when scenario.log_rate_hz is 0)
  /// A controller to fly instead of the one controller.type names (e.g. a user's own, through
  /// the library); null: the registry's.
  control::Controller* controller = nullptr;
  /// Also sees every step (e.g. a test's or a user's own measurements); may be null.
  sim::Observer* observer = nullptr;
};

struct RunOutput {
  sim::RunResult result;
  Metrics metrics;
  std::vector<control::ControllerEvent> events;  // mode switches, detections (events.csv)
};

/// Independent of every other run (no shared mutable state): safe to call from many threads.
RunOutput run_scenario(const Scenario& s, const RunOptions& options = {});

/// The trajectory a scenario flies.
std::unique_ptr<control::Trajectory> make_trajectory(const Scenario& s);

/// The true plant's parameters: the scenario's vehicle (model error is the controller's model's,
/// model_error.*).
model::VehicleParams true_vehicle(const Scenario& s);

}  // namespace rotorftc::scenario
