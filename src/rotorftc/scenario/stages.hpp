#pragma once
// The registries of the stages between the plant and the controller (plant truth -> sensors ->
// estimator -> controller -> actuator -> plant), as controllers.hpp is for the controller:
//  - sensors: every entry whose fitted() says so for the scenario is built and sampled at each
//    control step in registry order (sensors/sensor.hpp);
//  - estimator.type names one estimator (estimation/estimator.hpp);
//  - actuator.type names one actuator (sim/actuator.hpp).
// Adding a sensor or an estimator is one file pair (a class implementing the interface) and one
// line here in stages.cpp (with its keys in Scenario::fields()); docs/architecture.md.
#include <memory>
#include <vector>

#include "rotorftc/estimation/estimator.hpp"
#include "rotorftc/model/fault.hpp"
#include "rotorftc/sensors/sensor.hpp"
#include "rotorftc/sim/actuator.hpp"

namespace rotorftc::scenario {

struct Scenario;

/// What a stage is built from: the scenario, the control period (sensors sample at most once
/// per control step) and the flight's fault schedule (the stage acts out the faults aimed at it;
/// it must outlive the stage).
struct StageInputs {
  const Scenario& scenario;
  double control_period_s;
  const model::FaultSchedule* faults;
};

struct SensorEntry {
  const char* name;
  const char* doc;
  bool (*fitted)(const Scenario& s);
  std::unique_ptr<sensors::Sensor> (*make)(const StageInputs& in);
};

struct EstimatorEntry {
  const char* name;
  const char* doc;
  std::unique_ptr<estimation::Estimator> (*make)(const StageInputs& in);
};

struct ActuatorEntry {
  const char* name;
  const char* doc;
  std::unique_ptr<sim::Actuator> (*make)(const StageInputs& in);
};

const std::vector<SensorEntry>& sensor_registry();
const std::vector<EstimatorEntry>& estimator_registry();
const std::vector<ActuatorEntry>& actuator_registry();

/// The sensors the scenario fits, in registry order.
std::vector<std::unique_ptr<sensors::Sensor>> make_sensors(const StageInputs& in);
/// The estimator estimator.type names, the actuator actuator.type names (std::invalid_argument
/// for an unknown one; the loader has checked the names already).
std::unique_ptr<estimation::Estimator> make_estimator(const StageInputs& in);
std::unique_ptr<sim::Actuator> make_actuator(const StageInputs& in);

}  // namespace rotorftc::scenario
