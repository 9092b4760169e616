#include "rotorftc/scenario/runner.hpp"

#include <cmath>

#include "rotorftc/io/csv_log.hpp"
#include "rotorftc/math/random.hpp"
#include "rotorftc/math/rotation.hpp"

namespace rotorftc::scenario {
namespace {

/// The flight controller as the simulator's command source.
class ControllerSource final : public sim::CommandSource {
 public:
  ControllerSource(control::CascadeController& c, const control::Trajectory& traj, bool rotor_speed)
      : c_(c), traj_(traj), rotor_speed_(rotor_speed) {}
  Vec4 command(const sim::Observation& obs) override {
    control::ControllerInput in;
    in.t_s = obs.t_s;
    in.p_W_m = obs.truth.p_W_m;
    in.v_W_mps = obs.truth.v_W_mps;
    in.euler_rad = math::euler_from_quat(obs.truth.q_WB);
    attitude_.t_s = obs.t_s;  // the metrics of this control step reuse the angles
    attitude_.euler_rad = in.euler_rad;
    in.gyro_B_radps = obs.imu.gyro_B_radps;
    in.rotor_speed_rpm = obs.truth.rotor_speed_rpm;
    in.has_rotor_speed = rotor_speed_;
    return c_.update(in, traj_.evaluate(obs.t_s));
  }
  const AttitudeSample& attitude() const { return attitude_; }

 private:
  AttitudeSample attitude_;
  control::CascadeController& c_;
  const control::Trajectory& traj_;
  bool rotor_speed_;
};

class ControllerColumns final : public io::ExtraColumns {
 public:
  explicit ControllerColumns(const control::CascadeController& c) : c_(c) {}
  std::vector<std::string> names() const override { return controller_columns(); }
  void fill(const sim::StepContext&, double* o) const override {
    const control::ControllerStatus& s = c_.status();
    int i = 0;
    auto put3 = [&](const Vec3& v) {
      for (int k = 0; k < 3; ++k) o[i++] = v[k];
    };
    put3(s.p_ref_W_m);
    put3(s.euler_cmd_rad);
    put3(s.rate_cmd_radps);
    o[i++] = s.thrust_cmd_N;
    put3(s.moment_cmd_Nm);
    put3(s.xm_radps);
    put3(s.xhat_radps);
    put3(s.xdot_f_radps2);
    put3(s.v_radps2);
    put3(s.u_ad_radps2);
    put3(s.theta_hat_1ps);
    put3(s.sigma_hat_radps2);
    put3(s.omega_hat);
  }

 private:
  const control::CascadeController& c_;
};

}  // namespace

std::vector<std::string> controller_columns() {
  return {"x_ref_m",       "y_ref_m",       "z_ref_m",       "phi_cmd_rad",   "theta_cmd_rad",
          "psi_cmd_rad",   "p_cmd_radps",   "q_cmd_radps",   "r_cmd_radps",   "thrust_cmd_N",
          "mx_cmd_Nm",     "my_cmd_Nm",     "mz_cmd_Nm",     "xm_p_radps",    "xm_q_radps",
          "xm_r_radps",    "xhat_p_radps",  "xhat_q_radps",  "xhat_r_radps",  "xdot_f_p_radps2",
          "xdot_f_q_radps2", "xdot_f_r_radps2", "v_p_radps2", "v_q_radps2",    "v_r_radps2",
          "u_ad_p_radps2", "u_ad_q_radps2", "u_ad_r_radps2", "theta_hat_p",   "theta_hat_q",
          "theta_hat_r",   "sigma_hat_p",   "sigma_hat_q",   "sigma_hat_r",   "omega_hat_p",
          "omega_hat_q",   "omega_hat_r"};
}

std::unique_ptr<control::Trajectory> make_trajectory(const Scenario& s) {
  switch (s.trajectory.type) {
    case TrajectoryType::kHover: return std::make_unique<control::HoverTrajectory>(s.trajectory.hover);
    case TrajectoryType::kWaypoints:
      return std::make_unique<control::WaypointTrajectory>(s.trajectory.waypoints);
    case TrajectoryType::kHelix: break;
  }
  return std::make_unique<control::HelixTrajectory>(s.trajectory.helix);
}

RunOutput run_scenario(const Scenario& s, const RunOptions& options) {
  // The true plant may differ from the controller's model (mass and inertia scale).
  model::VehicleParams truth = s.vehicle;
  truth.mass_kg *= s.mass_scale;
  truth.inertia_kgm2 *= s.inertia_scale;
  const model::QuadrotorPlant plant(truth);

  model::FaultSchedule faults;
  for (const auto& f : s.faults) faults.add(f);

  sim::SimConfig cfg;
  cfg.dt_s = s.dt_s;
  cfg.duration_s = s.duration_s;
  cfg.integrator = s.integrator;
  cfg.control_decimation = s.control_decimation();
  cfg.crash_altitude_m = s.crash_altitude_m;

  using math::Stream;
  environment::WindModel wind(s.wind, math::derive_seed(s.seed, static_cast<std::uint64_t>(Stream::kTurbulence)));
  sensors::Imu imu(s.imu, s.seed);  // derives its gyro and accelerometer streams itself

  const auto traj = make_trajectory(s);
  const control::TrajectoryPoint start = traj->evaluate(0.0);
  model::PlantState initial = plant.hover_state(start.p_W_m + s.initial_offset_m, start.yaw_rad);

  control::CascadeController controller(s.vehicle, s.controller);
  control::ControllerInput in0;
  in0.p_W_m = initial.p_W_m;
  in0.euler_rad = math::euler_from_quat(initial.q_WB);
  in0.rotor_speed_rpm = initial.rotor_speed_rpm;
  in0.has_rotor_speed = true;
  controller.reset(in0);

  ControllerSource source(controller, *traj, s.measured_rotor_speed);
  MetricsAccumulator metrics(controller, std::isfinite(faults.first_onset_s()) ? faults.first_onset_s() : -1.0,
                             truth.rotor_speed_min_rpm, truth.rotor_speed_max_rpm, s.metrics.recovery_band_m,
                             s.metrics.settle_time_s, s.metrics.recovery_window_s);
  metrics.share_attitude(&source.attitude());
  sim::ObserverList observers;
  observers.add(&metrics);
  ControllerColumns columns(controller);
  std::unique_ptr<io::CsvLog> log;
  if (!options.log_path.empty() && s.log_rate_hz > 0) {
    log = std::make_unique<io::CsvLog>(options.log_path, s.log_rate_hz, plant, &columns);
    observers.add(log.get());
  }
  sim::Simulation simulation(plant, cfg, faults, &wind, &imu);
  RunOutput out;
  out.result = simulation.run(initial, source, &observers);
  metrics.set_reason(out.result.message);
  out.metrics = metrics.metrics();
  return out;
}

}  // namespace rotorftc::scenario
