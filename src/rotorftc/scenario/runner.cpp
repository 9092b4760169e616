#include "rotorftc/scenario/runner.hpp"

#include "rotorftc/scenario/flight.hpp"

namespace rotorftc::scenario {

std::unique_ptr<control::Trajectory> make_trajectory(const Scenario& s) {
  switch (s.trajectory.type) {
    case TrajectoryType::kHover:
      return std::make_unique<control::HoverTrajectory>(s.trajectory.hover);
    case TrajectoryType::kWaypoints:
      return std::make_unique<control::WaypointTrajectory>(s.trajectory.waypoints);
    case TrajectoryType::kHelix:
      break;
  }
  return std::make_unique<control::HelixTrajectory>(s.trajectory.helix);
}

model::VehicleParams true_vehicle(const Scenario& s) { return s.vehicle; }

RunOutput run_scenario(const Scenario& s, const RunOptions& options) {
  const FlightBuilder builder(s);
  Flight flight(builder, Pilot::kController, options.controller);
  return flight.run(options);
}

}  // namespace rotorftc::scenario
