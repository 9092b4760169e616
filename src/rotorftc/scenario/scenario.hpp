#pragma once
// A scenario: everything one closed-loop flight needs (vehicle, controller and gains, trajectory,
// faults, wind, sensors, rates, duration, seed). Defaults on the fields; a scenario file holds
// only what differs. Keys and their units, defaults and ranges: keys.hpp and docs/scenarios.md.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "rotorftc/control/cascade_controller.hpp"
#include "rotorftc/control/trajectory.hpp"
#include "rotorftc/environment/wind.hpp"
#include "rotorftc/model/fault.hpp"
#include "rotorftc/model/vehicle_params.hpp"
#include "rotorftc/sensors/imu.hpp"
#include "rotorftc/sim/simulation.hpp"

namespace rotorftc::scenario {

enum class TrajectoryType { kHelix, kHover, kWaypoints };

struct TrajectorySpec {
  TrajectoryType type = TrajectoryType::kHelix;
  control::HelixParams helix;
  control::HoverParams hover;
  control::WaypointParams waypoints;
};

struct MetricsSpec {
  double recovery_band_m = 0.1;   // recovered once the position error stays below this
  double settle_time_s = 0.0;     // position RMSE ignores the first settle_time_s
  double recovery_window_s = 1.0; // recovery judged on the RMS error over this sliding window
};

/// Gyro 1e-3 rad/s/sqrt(Hz), accelerometer 2e-2 m/s^2/sqrt(Hz): MEMS datasheet noise (ICM-20602,
/// BMI088) times a motor-vibration factor of about 5-20 (docs/environment.md).
inline sensors::ImuParams default_imu() {
  sensors::ImuParams p;
  p.gyro_noise_density_radps_rthz = 1e-3;
  p.accel_noise_density_mps2_rthz = 2e-2;
  return p;
}

struct Scenario {
  std::string name = "unnamed";
  std::string description;
  std::string vehicle_file;               // "" = built-in S500 (same as vehicles/s500.yaml)
  model::VehicleParams vehicle;           // loaded from vehicle_file
  double mass_scale = 1.0;                // true plant mass / model mass (model error)
  double inertia_scale = 1.0;             // true plant inertia / model inertia
  std::uint64_t seed = 1;
  double duration_s = 40.0;
  double dt_s = 1e-3;                     // physics step
  sim::Integrator integrator = sim::Integrator::kRk4;
  double crash_altitude_m = 0.0;          // crashed when -z drops below (the ground)
  control::ControllerParams controller;
  TrajectorySpec trajectory;
  Vec3 initial_offset_m = Vec3::Zero();   // initial position minus the trajectory's start
  std::vector<model::FaultEvent> faults;
  environment::WindParams wind;
  sensors::ImuParams imu = default_imu();  // realistic MEMS noise with vibration (docs/environment.md)
  bool measured_rotor_speed = false;      // controller sees the rotor speeds (ESC telemetry)
  double log_rate_hz = 100.0;             // 0 = no log
  MetricsSpec metrics;

  /// Cross-field checks (rates, dt, every block's validate()); throws io::InputError naming
  /// `origin` and the key.
  void validate(const std::string& origin) const;
  /// Physics steps per controller step (controller.rate_hz must divide 1 / dt_s).
  int control_decimation() const;
};

/// Loads a scenario file (with `base:` inheritance), then applies `overrides` ("key.path=value",
/// as from --set). Throws io::InputError "file:line: key = value: expected ...".
Scenario load_scenario(const std::string& path, const std::vector<std::string>& overrides = {});

/// Defaults plus overrides only (no file).
Scenario default_scenario(const std::vector<std::string>& overrides = {});

/// Applies one "key.path=value" override (value parsed as YAML).
void apply_override(Scenario& s, const std::string& assignment, const std::string& origin);

/// The fully resolved scenario as YAML (every key), so a run can be repeated exactly.
std::string to_yaml(const Scenario& s);

}  // namespace rotorftc::scenario
