#pragma once
// The controller registry: `controller.type` names one of these. Adding a controller is a new
// file with a class implementing control::Controller (and its params struct with fields()), a
// section for its params in Scenario::fields(), and one line in kControllers (controllers.cpp).
#include <memory>
#include <string>
#include <vector>

#include "rotorftc/control/controller.hpp"
#include "rotorftc/model/vehicle_params.hpp"

namespace rotorftc::scenario {

struct Scenario;

struct ControllerEntry {
  const char* name;
  const char* doc;
  /// Builds the controller from the scenario, with `model` as the controller's vehicle model.
  std::unique_ptr<control::Controller> (*make)(const Scenario& s,
                                               const model::VehicleParams& model);
};

const std::vector<ControllerEntry>& controller_registry();

/// The controller `s.controller_type` names (throws std::invalid_argument for an unknown one),
/// built from controller_model(s.model_error, model) (model_error.hpp; the gyro delay is the
/// IMU sensor stage's).
std::unique_ptr<control::Controller> make_controller(const Scenario& s,
                                                     const model::VehicleParams& model);

}  // namespace rotorftc::scenario
