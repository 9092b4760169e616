#pragma once
// A scenario: everything one closed-loop flight needs (vehicle, controller and gains, trajectory,
// faults, wind, sensors, rates, duration, seed). Defaults on the fields; a scenario file holds
// only what differs. Every key is declared once in Scenario::fields() (and the fields() of the
// parameter structs it holds); docs/scenarios.md lists them all.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "rotorftc/control/ftc/params.hpp"
#include "rotorftc/control/params.hpp"
#include "rotorftc/control/trajectory.hpp"
#include "rotorftc/environment/wind.hpp"
#include "rotorftc/io/schema_yaml.hpp"
#include "rotorftc/model/fault.hpp"
#include "rotorftc/model/vehicle_params.hpp"
#include "rotorftc/scenario/model_error.hpp"
#include "rotorftc/estimation/params.hpp"
#include "rotorftc/sensors/imu.hpp"
#include "rotorftc/sensors/magnetometer.hpp"
#include "rotorftc/sensors/position_fix.hpp"
#include "rotorftc/sensors/rotor_speed.hpp"
#include "rotorftc/sim/integrator.hpp"

namespace rotorftc::scenario {

enum class TrajectoryType { kHelix, kHover, kWaypoints };

struct TrajectorySpec {
  TrajectoryType type = TrajectoryType::kHelix;
  control::HelixParams helix;
  control::HoverParams hover;
  control::WaypointParams waypoints;

  template <class V>
  static void fields(V& v) {
    v.enumeration("type", &TrajectorySpec::type,
                  {{"helix", TrajectoryType::kHelix},
                   {"hover", TrajectoryType::kHover},
                   {"waypoints", TrajectoryType::kWaypoints}},
                  "reference trajectory");
    v.section("helix", &TrajectorySpec::helix);
    v.section("hover", &TrajectorySpec::hover);
    v.section("waypoints", &TrajectorySpec::waypoints);
  }
};

struct MetricsSpec {
  double recovery_band_m = 0.1;       // recovered once the position error stays below this
  double settle_time_s = 0.0;         // position RMSE ignores the first settle_time_s
  double settle_after_fault_s = 5.0;  // position_rmse_settled_m starts this long after the onset
  double recovery_window_s = 1.0;     // recovery judged on the RMS error over this sliding window

  template <class V>
  static void fields(V& v) {
    using param::Range;
    v.number("recovery_band_m", &MetricsSpec::recovery_band_m, "m", Range::open_closed(0, 1e3),
             "recovered once the windowed RMS position error stays below this band");
    v.number(
        "recovery_window_s", &MetricsSpec::recovery_window_s, "s", Range::closed(0, 100),
        "recovery is judged on the RMS position error over this sliding window (0: instantaneous)");
    v.number("settle_time_s", &MetricsSpec::settle_time_s, "s", Range::closed(0, 1e6),
             "position_rmse_m ignores the first settle_time_s");
    v.number("settle_after_fault_s", &MetricsSpec::settle_after_fault_s, "s", Range::closed(0, 1e6),
             "position_rmse_settled_m is taken from this long after the fault onset to the end");
  }
};

/// Gyro 1e-3 rad/s/sqrt(Hz), accelerometer 2e-2 m/s^2/sqrt(Hz): MEMS datasheet noise (ICM-20602,
/// BMI088) times a motor-vibration factor of about 5-20 (docs/environment.md); ranges 2000 deg/s
/// and 16 g, the datasheets' largest (docs/sensing.md).
inline sensors::ImuParams default_imu() {
  sensors::ImuParams p;
  p.gyro_noise_density_radps_rthz = 1e-3;
  p.accel_noise_density_mps2_rthz = 2e-2;
  p.gyro_range_radps = 34.9;
  p.accel_range_mps2 = 156.9;
  return p;
}

/// Names of the controllers `controller.type` may select (the registry, controllers.hpp).
std::vector<std::string> controller_type_names();
/// Names of the estimators `estimator.type` and actuators `actuator.type` may select (stages.hpp).
std::vector<std::string> estimator_type_names();
std::vector<std::string> actuator_type_names();

struct Scenario {
  std::string name = "unnamed";
  std::string description;
  std::string vehicle_file;      // "" = built-in S500 (same as vehicles/s500.yaml)
  model::VehicleParams vehicle;  // the file's vehicle with vehicle_overrides applied
  std::uint64_t seed = 1;
  double duration_s = 40.0;
  double dt_s = 1e-3;  // physics step
  sim::Integrator integrator = sim::Integrator::kRk4;
  double crash_altitude_m = 0.0;  // crashed when -z drops below (the ground)
  double max_inverted_s = 2.0;    // lost_control once upside down this long in total
  std::string controller_type = "indi_mrac";
  control::CascadeParams controller;  // the cascade's gains (indi_mrac, indi)
  control::ftc::FtcIndiParams ftc;    // ftc_indi's gains (controller.ftc.*)
  control::NdiParams ndi;             // ndi's rate law (controller.ndi.*)
  control::PidParams pid;             // pid's attitude and rate loops (controller.pid.*)
  ModelErrorParams model_error;       // the controller's model against the truth (model_error.*)
  TrajectorySpec trajectory;
  Vec3 initial_offset_m = Vec3::Zero();    // initial position minus the trajectory's start
  Vec3 initial_euler_rad = Vec3::Zero();   // initial roll, pitch, yaw on top of the start yaw
  Vec3 initial_rate_radps = Vec3::Zero();  // initial body rates p, q, r
  std::vector<model::FaultEvent> faults;
  environment::WindParams wind;
  sensors::ImuParams imu = default_imu();  // MEMS noise with vibration (docs/environment.md)
  sensors::RotorSpeedParams rotor_speed;   // ESC telemetry (sensors.rotor_speed.*)
  sensors::PositionFixParams position_fix;  // mocap / GPS (sensors.position.*)
  sensors::MagParams mag;                   // magnetometer (sensors.mag.*)
  std::string estimator_type = "truth";     // the estimator stage (stages.hpp)
  estimation::EstimatorParams estimator;    // its settings (estimator.ekf.*, ...)
  std::string actuator_type = "esc";        // the actuator stage (stages.hpp)
  double actuator_delay_s = 0.0;            // controller -> ESC latency (actuator.delay_s)
  double log_rate_hz = 100.0;            // 0 = no log
  MetricsSpec metrics;

  // Bookkeeping of the loaders (not keys): vehicle_overrides as given, in order, re-applied
  // whenever the vehicle file changes; where each key's value came from, for messages.
  std::vector<std::pair<std::string, std::string>> vehicle_override_log;  // key, YAML text
  io::OriginMap origins;

  template <class V>
  static void fields(V& v) {
    using param::Range;
    using S = Scenario;
    v.text("name", &S::name, "scenario name (titles, summaries)");
    v.text("description", &S::description, "free text");
    v.text(
        "vehicle", &S::vehicle_file,
        "vehicle file, relative to the scenario file; empty = built-in S500 (vehicles/s500.yaml)");
    v.section("vehicle_overrides", &S::vehicle);
    v.integer("seed", &S::seed, "", Range::closed(0, 1e15),
              "master seed of turbulence and sensor noise");
    v.number("duration_s", &S::duration_s, "s", Range::open_closed(0, 1e6), "flight duration");
    v.number("sim.dt_s", &S::dt_s, "s", Range::closed(1e-6, 0.1), "physics step");
    v.enumeration("sim.integrator", &S::integrator,
                  {{"rk4", sim::Integrator::kRk4}, {"euler", sim::Integrator::kEuler}},
                  "fixed-step integrator");
    v.number("sim.crash_altitude_m", &S::crash_altitude_m, "m",
             Range::closed_open(-param::kInf, 1e6),
             "the run stops as crashed when the altitude -z drops below this (-inf: no ground)");
    v.number("sim.max_inverted_s", &S::max_inverted_s, "s", Range::open_closed(0, param::kInf),
             "the run stops as lost_control once the vehicle has been upside down (body z axis "
             "above the horizon) this long in total; a flight that ends upside down is "
             "lost_control too (.inf: the rule is off, e.g. for open-loop studies)");
    v.vec3("initial.offset_m", &S::initial_offset_m, "m", Range::closed(-1e3, 1e3),
           "initial position minus the trajectory's start (NED)");
    v.vec3("initial.euler_rad", &S::initial_euler_rad, "rad", Range::closed(-kPi, kPi),
           "initial attitude as ZYX Euler angles roll, pitch, yaw; the yaw adds to the "
           "trajectory's start yaw ([pi, 0, 0]: upside down)");
    v.vec3("initial.rate_radps", &S::initial_rate_radps, "rad/s", Range::closed(-100, 100),
           "initial body rates p, q, r (FRD)");
    v.section("sensors", &S::imu);
    v.section("sensors.rotor_speed", &S::rotor_speed);
    v.section("sensors.position", &S::position_fix);
    v.section("sensors.mag", &S::mag);
    v.choice("estimator.type", &S::estimator_type, estimator_type_names(),
             "the state estimator the controller flies on (truth: the true state; ekf: "
             "error-state Kalman filter on the IMU with position fix and magnetometer; "
             "complementary: attitude filter with lever-arm correction; docs/sensing.md)");
    v.section("estimator", &S::estimator);
    v.choice("actuator.type", &S::actuator_type, actuator_type_names(),
             "the actuator stage between the controller and the motors (esc: each motor gets its "
             "command, actuator faults act on it)");
    v.number("actuator.delay_s", &S::actuator_delay_s, "s", Range::closed(0, 0.5),
             "latency from the controller to the ESCs, for every controller: a command reaches "
             "the motors at the first control step at or after the delay (whole control "
             "periods)");
    v.number("log.rate_hz", &S::log_rate_hz, "Hz", Range::closed(0, 1e6),
             "log rows per second; 0 = no log (metrics only)");
    v.section("metrics", &S::metrics);
    v.section("wind", &S::wind);
    v.section("trajectory", &S::trajectory);
    v.list("faults", &S::faults, static_cast<std::size_t>(model::FaultSchedule::kMaxEvents), "",
           "faults of a rotor, an actuator or a gyro axis (faults[].target); each item takes the "
           "faults[] keys; default: none");
    v.choice("controller.type", &S::controller_type, controller_type_names(),
             "the flight controller (docs/controller.md)");
    v.section("controller", &S::controller);
    v.section("controller.ftc", &S::ftc);
    v.section("controller.ndi", &S::ndi);
    v.section("controller.pid", &S::pid);
    v.section("model_error", &S::model_error);
  }

  /// Cross-field checks (rates, dt, rotor numbers, every block's validate()); throws
  /// text::InputError naming where the offending key was set (or `origin`) and the key.
  void validate(const std::string& origin) const;
  /// Physics steps per controller step (controller.rate_hz must divide 1 / dt_s).
  int control_decimation() const;
};

/// Loads a scenario file (with `base:` inheritance), then applies `overrides` ("key.path=value",
/// as from --set). Throws text::InputError "file:line: key = value: expected ...".
Scenario load_scenario(const std::string& path, const std::vector<std::string>& overrides = {});

/// Defaults plus overrides only (no file).
Scenario default_scenario(const std::vector<std::string>& overrides = {});

/// Applies one "key.path=value" override (value parsed as YAML); `origin` names it in messages
/// ("--set", "campaign"). Relative vehicle paths are taken from the working directory.
void apply_override(Scenario& s, const std::string& assignment, const std::string& origin);

/// The fully resolved scenario as YAML: every key, the vehicle by value under
/// vehicle_overrides (so the file stands alone: rerunning it gives the same numbers anywhere).
std::string to_yaml(const Scenario& s);

}  // namespace rotorftc::scenario
