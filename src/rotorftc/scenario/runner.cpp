#include "rotorftc/scenario/runner.hpp"

#include <cmath>

#include "rotorftc/io/csv_log.hpp"
#include "rotorftc/math/random.hpp"
#include "rotorftc/math/rotation.hpp"
#include "rotorftc/scenario/controllers.hpp"

namespace rotorftc::scenario {
namespace {

/// A flight controller as the simulator's command source. The observation it builds is kept
/// for the metrics of the same control step.
class ControllerSource final : public sim::CommandSource {
 public:
  ControllerSource(control::Controller& c, const control::Trajectory& traj, bool rotor_speed)
      : c_(c), traj_(traj), rotor_speed_(rotor_speed) {}
  RotorVector command(const sim::Observation& o) override {
    obs_.t_s = o.t_s;
    obs_.p_W_m = o.truth.p_W_m;
    obs_.v_W_mps = o.truth.v_W_mps;
    obs_.q_WB = o.truth.q_WB;
    obs_.euler_rad = math::euler_from_quat(o.truth.q_WB);
    obs_.gyro_B_radps = o.imu.gyro_B_radps;
    obs_.accel_B_mps2 = o.imu.accel_B_mps2;
    obs_.rotor_speed_rpm = o.truth.rotor_speed_rpm;
    obs_.has_rotor_speed = rotor_speed_;
    obs_.ref = traj_.evaluate(o.t_s);
    RotorVector cmd = c_.update(obs_);
    control::ControllerEvent e;
    while (n_events_ < kMaxEvents && c_.pop_event(&e)) events_[n_events_++] = e;
    return cmd;
  }
  const control::ControllerObservation& observation() const { return obs_; }
  std::vector<control::ControllerEvent> events() const {
    return {events_.begin(), events_.begin() + n_events_};
  }

 private:
  static constexpr std::size_t kMaxEvents = 256;  // kept per flight (events past it are dropped)
  control::Controller& c_;
  const control::Trajectory& traj_;
  bool rotor_speed_;
  control::ControllerObservation obs_;
  std::array<control::ControllerEvent, kMaxEvents> events_{};
  std::size_t n_events_ = 0;
};

/// The controller's telemetry as log columns.
class TelemetryColumns final : public io::ExtraColumns {
 public:
  explicit TelemetryColumns(const control::Controller& c) : c_(c) {}
  std::vector<std::string> names() const override { return c_.telemetry_names(); }
  void fill(const sim::StepContext&, double* out) const override { c_.write_telemetry(out); }

 private:
  const control::Controller& c_;
};

}  // namespace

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

model::VehicleParams true_vehicle(const Scenario& s) {
  model::VehicleParams truth = s.vehicle;
  truth.mass_kg *= s.mass_scale;
  truth.inertia_kgm2 *= s.inertia_scale;
  return truth;
}

RunOutput run_scenario(const Scenario& s, const RunOptions& options) {
  // The true plant may differ from the controller's model (mass and inertia scale).
  const model::MultirotorPlant plant(true_vehicle(s));

  model::FaultSchedule faults(plant.n_rotors());
  for (const auto& f : s.faults) faults.add(f);

  sim::SimConfig cfg;
  cfg.dt_s = s.dt_s;
  cfg.duration_s = s.duration_s;
  cfg.integrator = s.integrator;
  cfg.control_decimation = s.control_decimation();
  cfg.crash_altitude_m = s.crash_altitude_m;
  cfg.max_inverted_s = s.max_inverted_s;

  using math::Stream;
  environment::WindModel wind(
      s.wind, math::derive_seed(s.seed, static_cast<std::uint64_t>(Stream::kTurbulence)));
  sensors::Imu imu(s.imu, s.seed);  // derives its gyro and accelerometer streams itself

  const auto traj = make_trajectory(s);
  const control::TrajectoryPoint start = traj->evaluate(0.0);
  model::PlantState initial = plant.hover_state(start.p_W_m + s.initial_offset_m, start.yaw_rad);
  if (s.initial_euler_rad != Vec3::Zero()) {
    const Vec3 e = s.initial_euler_rad + Vec3(0.0, 0.0, start.yaw_rad);
    initial.q_WB = math::quat_from_euler(e);
  }
  initial.omega_B_radps = s.initial_rate_radps;

  std::unique_ptr<control::Controller> own;
  control::Controller* controller = options.controller;
  if (controller == nullptr) {
    own = make_controller(s, s.vehicle);
    controller = own.get();
  }
  control::ControllerObservation obs0;
  obs0.p_W_m = initial.p_W_m;
  obs0.q_WB = initial.q_WB;
  obs0.euler_rad = math::euler_from_quat(initial.q_WB);
  obs0.rotor_speed_rpm = initial.rotor_speed_rpm;
  obs0.has_rotor_speed = true;
  obs0.ref = start;
  controller->reset(obs0);

  ControllerSource source(*controller, *traj, s.measured_rotor_speed);
  MetricsConfig mc;
  mc.fault_onset_s =
      std::isfinite(faults.first_onset_s()) ? faults.first_onset_s() : kNotApplicable;
  mc.recovery_band_m = s.metrics.recovery_band_m;
  mc.settle_time_s = s.metrics.settle_time_s;
  mc.settle_after_fault_s = s.metrics.settle_after_fault_s;
  mc.recovery_window_s = s.metrics.recovery_window_s;
  MetricsAccumulator metrics(*controller, source.observation(), plant.airframe(), mc);
  sim::ObserverList observers;
  observers.add(&metrics);
  observers.add(options.observer);
  TelemetryColumns columns(*controller);
  std::unique_ptr<io::CsvLog> log;
  if (!options.log_path.empty() && s.log_rate_hz > 0) {
    log = std::make_unique<io::CsvLog>(options.log_path, s.log_rate_hz, plant, &columns, s.dt_s);
    observers.add(log.get());
  }
  sim::Simulation simulation(plant, cfg, faults, &wind, &imu);
  RunOutput out;
  out.result = simulation.run(initial, source, &observers);
  if (log) log->close();  // throws io::IoError if the log could not be written whole
  metrics.set_reason(out.result.message);
  out.metrics = metrics.metrics();
  out.events = source.events();
  return out;
}

}  // namespace rotorftc::scenario
