#include "rotorftc/scenario/controllers.hpp"

#include <stdexcept>

#include "rotorftc/control/cascade_controller.hpp"
#include "rotorftc/control/ftc/ftc_indi_controller.hpp"
#include "rotorftc/control/ndi_controller.hpp"
#include "rotorftc/control/pid_controller.hpp"
#include "rotorftc/scenario/model_error.hpp"
#include "rotorftc/scenario/scenario.hpp"

namespace rotorftc::scenario {
namespace {

std::unique_ptr<control::Controller> make_indi_mrac(const Scenario& s,
                                                    const model::VehicleParams& m) {
  return std::make_unique<control::CascadeController>(m, s.controller);
}

std::unique_ptr<control::Controller> make_indi(const Scenario& s, const model::VehicleParams& m) {
  control::CascadeParams p = s.controller;
  p.mrac.enabled = false;  // INDI alone: v = A_m x + k_g R
  return std::make_unique<control::CascadeController>(m, p);
}

// The controller's model from the vehicle model (any rotor count and layout); one rate key for
// every controller (controller.rate_hz); with controller.ftc.latency.from_scenario, the latencies
// it compensates are the scenario's own (model_error.gyro_delay_steps stays unknown to it).
std::unique_ptr<control::Controller> make_ftc_indi(const Scenario& s,
                                                   const model::VehicleParams& m) {
  control::ftc::FtcIndiParams p = s.ftc;
  p.rate_hz = s.controller.rate_hz;
  if (p.latency.from_scenario) {
    p.latency.from_scenario = false;
    p.latency.gyro_s = s.imu.delay_s;
    p.latency.rotor_speed_s = s.rotor_speed.rate_hz > 0 ? s.rotor_speed.delay_s : 0.0;
    p.latency.actuator_s = s.actuator_delay_s;
  }
  return std::make_unique<control::ftc::FtcIndiController>(m, p);
}

// The baselines fly the cascade's position loop, allocation and rate (controller.position.*,
// controller.allocation.*, controller.rate_hz); ndi also its attitude loop (controller.attitude.*).
std::unique_ptr<control::Controller> make_ndi(const Scenario& s, const model::VehicleParams& m) {
  return std::make_unique<control::NdiController>(m, s.controller, s.ndi);
}

std::unique_ptr<control::Controller> make_pid(const Scenario& s, const model::VehicleParams& m) {
  return std::make_unique<control::PidController>(m, s.controller, s.pid);
}

}  // namespace

const std::vector<ControllerEntry>& controller_registry() {
  static const std::vector<ControllerEntry> registry = {
      {"indi_mrac", "the paper: position PID, attitude P, robust MRAC on INDI (controller.*)",
       &make_indi_mrac},
      {"indi", "the same cascade with MRAC off (the paper's ablation)", &make_indi},
      {"ftc_indi",
       "fault-tolerant INDI: fault detection, WLS allocation, spinning hover after a "
       "complete rotor loss (controller.ftc.*, docs/ftc.md)",
       &make_ftc_indi},
      {"pid",
       "PX4's cascade: position PID, quaternion attitude P with yaw weight, rate PID with "
       "feed-forward and anti-windup (controller.pid.*, docs/baselines.md)",
       &make_pid},
      {"ndi",
       "nonlinear dynamic inversion of the rate dynamics from the model, the cascade's outer "
       "loops (controller.ndi.*, docs/baselines.md)",
       &make_ndi},
  };
  return registry;
}

std::vector<std::string> controller_type_names() {
  std::vector<std::string> names;
  for (const auto& e : controller_registry()) names.emplace_back(e.name);
  return names;
}

std::unique_ptr<control::Controller> make_controller(const Scenario& s,
                                                     const model::VehicleParams& model) {
  // The one place the model error in the controller's model enters (the gyro delay is the IMU
  // sensor stage's, stages.cpp); the plant never sees it (flight.cpp builds it from the vehicle).
  const model::VehicleParams believed = controller_model(s.model_error, model);
  for (const auto& e : controller_registry())
    if (s.controller_type == e.name) return e.make(s, believed);
  throw std::invalid_argument("controller.type = " + s.controller_type + ": unknown controller");
}

}  // namespace rotorftc::scenario
