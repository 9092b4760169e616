#pragma once
// Glue: flies FtcIndiController through the real engine (sim::Simulation with
// model::QuadrotorPlant, model::FaultSchedule, environment::WindModel, sensors::Imu), with a small
// CommandSource adapter (Vec4 <-> RotorVector). Test code only: the integrator replaces it with the
// scenario runner's `controller.type: ftc_indi` once airframes are data.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "rotorftc/control/ftc/ftc_indi_controller.hpp"
#include "rotorftc/control/trajectory.hpp"
#include "rotorftc/environment/wind.hpp"
#include "rotorftc/math/random.hpp"
#include "rotorftc/math/rotation.hpp"
#include "rotorftc/model/fault.hpp"
#include "rotorftc/model/quadrotor.hpp"
#include "rotorftc/sensors/imu.hpp"
#include "rotorftc/sim/simulation.hpp"

namespace rotorftc::ftc_testing {

struct FlightConfig {
  double duration_s = 40.0;
  double dt_s = 1e-3;
  bool hover = false;                        // hover at hover_point instead of the helix
  Vec3 hover_point_W_m{0.0, 0.0, -10.0};
  control::HelixParams helix;                // the paper's helix (centre [0, 0, -2])
  std::vector<model::FaultEvent> faults;
  bool turbulence = false;                   // Dryden, W20 below
  double w20_mps = 15.0;
  bool imu_noise = true;                     // the paper scenario's defaults
  std::uint64_t seed = 1;
  Vec3 initial_euler_rad = Vec3::Zero();
  Vec3 initial_rates_radps = Vec3::Zero();
  double mass_kg = 1.6;                      // the vehicle's mass (plant and controller model)
  double mass_scale = 1.0;                   // true mass / model mass (model error)
  double crash_altitude_m = 0.0;             // ground
  control::ftc::FtcIndiParams params;
  double sample_hz = 0.0;                    // > 0: keep a time series at this rate
  bool measured_rotor_speed = true;          // false: the controller's actuator model instead
  int known_fault_rotor = -1;                // >= 0: declared to the controller at the start
  double known_fault_effectiveness = 0.0;
  bool start_spinning = false;               // start at the spinning equilibrium of that fault
};

struct Sample {
  double t, ex, ey, ez, tilt, spin, mode;
  double e_hat[4];
  double rpm[4];
};

struct FlightResult {
  sim::Status status = sim::Status::kRunning;
  std::string message;
  double t_end_s = 0.0;
  double onset_s = -1.0;
  double rmse_total_m = 0.0;
  double rmse_from_onset_m = 0.0;
  double rmse_from_onset5_m = 0.0;     // from onset + 5 s
  double max_err_from_onset_m = 0.0;
  double max_sink_m = 0.0;             // max (z - z_ref) after the onset (below the reference)
  double longest_inverted_s = 0.0;     // longest stretch with z_B more than 90 deg from down
  double max_tilt_late_rad = 0.0;      // max tilt from onset + 5 s
  int detected_rotor = -1;             // 0-based
  double detection_time_s = -1.0;
  std::vector<control::ControllerEvent> events;
  RotorVector e_hat_final;
  RotorVector e_hat_at_onset2;         // 2 s after the onset
  int final_mode = 0;
  double final_error_m = 0.0;          // |p - p_ref| at the end
  double max_yaw_error_from_onset_rad = 0.0;  // |psi - psi_ref| after the onset
  double max_residual_radps2 = 0.0;    // max |r| of the FDI (moments, weighted thrust)
  double rms_residual_thrust_mps2 = 0.0;  // RMS of the accelerometer residual
  double max_candidate_loss = 0.0;     // max apparent loss of the best-explaining rotor
  Vec4 mean_rpm_late = Vec4::Zero();   // from onset + 5 s
  double mean_spin_late = 0.0;
  double mean_tilt_late = 0.0;
  std::vector<Sample> samples;
  bool completed() const {
    return status == sim::Status::kCompleted && longest_inverted_s < 0.5;
  }
};

/// The airframe the controller is given: B from the "+" geometry of the vehicle.
inline control::ftc::Airframe s500_airframe() {
  return control::ftc::plus_quad_airframe(model::VehicleParams{});
}

class FtcSource final : public sim::CommandSource {
 public:
  FtcSource(control::ftc::FtcIndiController& c, const control::Trajectory& t, bool rotor_speed)
      : c_(c), traj_(t), rotor_speed_(rotor_speed) {}
  Vec4 command(const sim::Observation& obs) override {
    control::ControllerObservation o;
    o.t_s = obs.t_s;
    o.p_W_m = obs.truth.p_W_m;
    o.v_W_mps = obs.truth.v_W_mps;
    o.q_WB = obs.truth.q_WB;
    o.euler_rad = math::euler_from_quat(obs.truth.q_WB);
    o.gyro_B_radps = obs.imu.gyro_B_radps;
    o.accel_B_mps2 = obs.imu.accel_B_mps2;
    o.rotor_speed_rpm = obs.truth.rotor_speed_rpm;
    o.has_rotor_speed = rotor_speed_;
    o.ref = traj_.evaluate(obs.t_s);
    const RotorVector cmd = c_.update(o);
    control::ControllerEvent e;
    while (c_.pop_event(&e)) events.push_back(e);
    return Vec4(cmd[0], cmd[1], cmd[2], cmd[3]);
  }
  std::vector<control::ControllerEvent> events;

 private:
  control::ftc::FtcIndiController& c_;
  const control::Trajectory& traj_;
  bool rotor_speed_;
};

class FlightObserver final : public sim::Observer {
 public:
  FlightObserver(const control::Trajectory& t, const control::ftc::FtcIndiController& c,
                 double onset, double sample_hz, FlightResult* r)
      : traj_(t), c_(c), onset_(onset), sample_dt_(sample_hz > 0 ? 1.0 / sample_hz : -1.0), r_(r) {}
  void on_step(const sim::StepContext& ctx) override {
    const double t = ctx.t_s;
    const Vec3 e = ctx.state.p_W_m - traj_.evaluate(t).p_W_m;
    const double e2 = e.squaredNorm();
    {
      const auto& fs = c_.monitor().status();
      r_->max_residual_radps2 = std::max(r_->max_residual_radps2, fs.residual_norm);
      res_T2_ += fs.residual_thrust_mps2 * fs.residual_thrust_mps2;
      if (fs.candidate >= 0 && (onset_ < 0 || t < onset_))
        r_->max_candidate_loss = std::max(r_->max_candidate_loss, -fs.candidate_de);
    }
    const Vec3 zb = ctx.state.q_WB * Vec3::UnitZ();
    const double tilt = std::acos(std::clamp(zb.z(), -1.0, 1.0));
    s_all_ += e2;
    ++n_all_;
    if (onset_ >= 0 && t >= onset_) {
      s_on_ += e2;
      ++n_on_;
      r_->max_err_from_onset_m = std::max(r_->max_err_from_onset_m, std::sqrt(e2));
      r_->max_sink_m = std::max(r_->max_sink_m, e.z());
      const double yaw_err = math::wrap_pi(math::euler_from_quat(ctx.state.q_WB).z() -
                                           traj_.evaluate(t).yaw_rad);
      r_->max_yaw_error_from_onset_rad =
          std::max(r_->max_yaw_error_from_onset_rad, std::abs(yaw_err));
      if (t >= onset_ + 5.0) {
        s_on5_ += e2;
        ++n_on5_;
        r_->max_tilt_late_rad = std::max(r_->max_tilt_late_rad, tilt);
        rpm_late_ += ctx.state.rotor_speed_rpm;
        spin_late_ += c_.status().spin_radps;
        tilt_late_ += tilt;
      }
      if (r_->e_hat_at_onset2.size() == 0 && t >= onset_ + 2.0)
        r_->e_hat_at_onset2 = c_.monitor().effectiveness();
    }
    r_->final_error_m = std::sqrt(e2);
    if (tilt > 0.5 * kPi) {
      inverted_ += 1.0;
      r_->longest_inverted_s = std::max(r_->longest_inverted_s, inverted_ * dt_);
    } else {
      inverted_ = 0.0;
    }
    if (sample_dt_ > 0 && t >= next_sample_) {
      next_sample_ += sample_dt_;
      Sample s{};
      s.t = t;
      s.ex = e.x();
      s.ey = e.y();
      s.ez = e.z();
      s.tilt = tilt;
      s.spin = c_.status().spin_radps;
      s.mode = static_cast<double>(static_cast<int>(c_.status().mode));
      for (int i = 0; i < 4; ++i) {
        s.e_hat[i] = c_.monitor().effectiveness()[i];
        s.rpm[i] = ctx.state.rotor_speed_rpm[i];
      }
      r_->samples.push_back(s);
    }
  }
  void finish() {
    r_->rmse_total_m = n_all_ ? std::sqrt(s_all_ / n_all_) : 0.0;
    r_->rms_residual_thrust_mps2 = n_all_ ? std::sqrt(res_T2_ / n_all_) : 0.0;
    r_->rmse_from_onset_m = n_on_ ? std::sqrt(s_on_ / n_on_) : 0.0;
    r_->rmse_from_onset5_m = n_on5_ ? std::sqrt(s_on5_ / n_on5_) : 0.0;
    if (n_on5_) {
      r_->mean_rpm_late = rpm_late_ / n_on5_;
      r_->mean_spin_late = spin_late_ / n_on5_;
      r_->mean_tilt_late = tilt_late_ / n_on5_;
    }
  }
  double dt_ = 1e-3;

 private:
  const control::Trajectory& traj_;
  const control::ftc::FtcIndiController& c_;
  double onset_, sample_dt_, next_sample_ = 0.0;
  FlightResult* r_;
  double s_all_ = 0, s_on_ = 0, s_on5_ = 0;
  double n_all_ = 0, n_on_ = 0, n_on5_ = 0;
  double inverted_ = 0.0;
  double res_T2_ = 0.0;
  Vec4 rpm_late_ = Vec4::Zero();
  double spin_late_ = 0.0, tilt_late_ = 0.0;
};

inline FlightResult fly(const FlightConfig& cfg) {
  model::VehicleParams truth;
  truth.mass_kg = cfg.mass_kg * cfg.mass_scale;
  model::VehicleParams model_vehicle;
  model_vehicle.mass_kg = cfg.mass_kg;
  const model::QuadrotorPlant plant(truth);
  model::FaultSchedule faults;
  for (const auto& f : cfg.faults) faults.add(f);

  sim::SimConfig sc;
  sc.dt_s = cfg.dt_s;
  sc.duration_s = cfg.duration_s;
  sc.control_decimation =
      std::max(1, static_cast<int>(std::lround(cfg.params.dt_s() / cfg.dt_s)));
  sc.crash_altitude_m = cfg.crash_altitude_m;

  environment::WindParams wp;
  wp.dryden.enabled = cfg.turbulence;
  wp.dryden.w20_mps = cfg.w20_mps;
  environment::WindModel wind(
      wp, math::derive_seed(cfg.seed, static_cast<std::uint64_t>(math::Stream::kTurbulence)));
  sensors::ImuParams ip;
  if (cfg.imu_noise) {
    ip.gyro_noise_density_radps_rthz = 1e-3;
    ip.accel_noise_density_mps2_rthz = 2e-2;
  }
  sensors::Imu imu(ip, cfg.seed);

  control::HelixTrajectory helix(cfg.helix);
  control::HoverParams hp;
  hp.p_W_m = cfg.hover_point_W_m;
  control::HoverTrajectory hov(hp);
  const control::Trajectory& traj =
      cfg.hover ? static_cast<const control::Trajectory&>(hov) : helix;
  const control::TrajectoryPoint start = traj.evaluate(0.0);
  model::PlantState initial = plant.hover_state(start.p_W_m, start.yaw_rad);
  if (cfg.initial_euler_rad.squaredNorm() > 0) initial.q_WB = math::quat_from_euler(cfg.initial_euler_rad);
  initial.omega_B_radps = cfg.initial_rates_radps;
  if (cfg.start_spinning && cfg.known_fault_rotor >= 0) {
    RotorVector e = RotorVector::Ones(4);
    e[cfg.known_fault_rotor] = cfg.known_fault_effectiveness;
    const auto eq = control::ftc::solve_spin_equilibrium(s500_airframe(), e, cfg.known_fault_rotor,
                                                         cfg.params.spin);
    const Vec3 n = eq.n_B;
    initial.q_WB = math::quat_from_euler(Vec3(std::atan2(n.y(), n.z()), -std::asin(n.x()), 0.0));
    initial.omega_B_radps = eq.omega_B_radps;
    for (int i = 0; i < 4; ++i) initial.rotor_speed_rpm[i] = eq.rotor_rpm[i];
  }

  control::ftc::FtcIndiController ctrl(control::ftc::plus_quad_airframe(model_vehicle), cfg.params);
  control::ControllerObservation o0;
  o0.t_s = 0.0;
  o0.p_W_m = initial.p_W_m;
  o0.q_WB = initial.q_WB;
  o0.euler_rad = math::euler_from_quat(initial.q_WB);
  o0.gyro_B_radps = initial.omega_B_radps;
  o0.accel_B_mps2 = Vec3(0.0, 0.0, -truth.gravity_mps2);
  o0.rotor_speed_rpm = RotorVector(4);
  for (int i = 0; i < 4; ++i) o0.rotor_speed_rpm[i] = initial.rotor_speed_rpm[i];
  o0.has_rotor_speed = true;
  o0.ref = start;
  ctrl.reset(o0);
  if (cfg.known_fault_rotor >= 0)
    ctrl.declare_fault(0.0, cfg.known_fault_rotor, cfg.known_fault_effectiveness);

  FlightResult r;
  const double onset = std::isfinite(faults.first_onset_s()) ? faults.first_onset_s() : -1.0;
  r.onset_s = onset;
  FtcSource src(ctrl, traj, cfg.measured_rotor_speed);
  FlightObserver obs(traj, ctrl, onset, cfg.sample_hz, &r);
  obs.dt_ = cfg.dt_s;
  sim::Simulation simulation(plant, sc, faults, &wind, &imu);
  const sim::RunResult rr = simulation.run(initial, src, &obs);
  obs.finish();
  r.status = rr.status;
  r.message = rr.message;
  r.t_end_s = rr.end_time_s;
  const control::FaultDiagnosis d = ctrl.diagnosis();
  r.detected_rotor = d.detected_rotor;
  r.detection_time_s = d.detection_time_s;
  r.e_hat_final = d.effectiveness_estimate;
  r.final_mode = static_cast<int>(ctrl.status().mode);
  r.events = src.events;
  return r;
}

inline model::FaultEvent step_fault(int rotor0, double loss, double t_s = 10.0) {
  model::FaultEvent e;
  e.rotor = rotor0;
  e.loss = loss;
  e.t_start_s = t_s;
  return e;
}

/// The severe cases: the helix raised to 10 m.
inline FlightConfig raised(FlightConfig c) {
  c.helix.centre_W_m = Vec3(0.0, 0.0, -10.0);
  return c;
}

}  // namespace rotorftc::ftc_testing
